# map_server map in UTM coordinates (origin 5e6 m north)
image: "maps/site.pgm"
mode: scale
resolution: 0.050000
origin: [412345.250000, 5012345.500000, 0.000000]
negate: 1
occupied_thresh: 0.65
free_thresh: 0.25
