image: map.pgm
mode: trinary
resolution: 0.05
origin: [-1.025, -3.525, 0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
image_sha256: f439375ae2b92093d3672fd10f98c8f3e7455dd381e8ee2fa7d19bbfa3d61d84
