image: map.pgm
mode: trinary
resolution: 0.05
origin: [-1.025, -1.025, 0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
image_sha256: 2a12a0551076c34dade88fa3abda5290d3c17509b8ed814453ad3a3756cefc23
