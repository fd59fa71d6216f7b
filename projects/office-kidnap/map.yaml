image: map.pgm
mode: trinary
resolution: 0.05
origin: [-1.025, -1.025, 0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
image_sha256: 5a945a26e614ec9c21d89134d05d69864b3bc921249ceac754bac3f7bf7a6a4d
