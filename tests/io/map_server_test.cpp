// placeholder, tests come with the implementation
