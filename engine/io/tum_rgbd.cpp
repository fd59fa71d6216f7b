// placeholder, implemented in a following change
