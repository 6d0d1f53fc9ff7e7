image: rooms-loop.pgm
mode: trinary
resolution: 0.05
origin: [-1, -7.5, 0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
sensornet_encoding: exact_occupancy_v1
