image: map.pgm
mode: trinary
resolution: 0.05
origin: [-1.025, -1.175, 0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
image_sha256: 3b4c56fdcf4e3f23d9174bb423ad10a068fa9f5b4219c5a8c4a3a1f2c405877d
