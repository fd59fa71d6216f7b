image: map.pgm
mode: trinary
resolution: 0.05
origin: [-1.025, -1.025, 0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
image_sha256: 2a82ed054065e7dc2abee758c9502ca3e6806080f7c836b94cee87e7273f0fdf
