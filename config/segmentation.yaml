# Track-crop segmenter (lidar_completion/TrackCropNodelet, `segmenter_node track_crop`).
margin: 0.0          # metres added on every side of a track box before cropping (PCN: 0)
min_points: 1        # objects with fewer points inside their box are not published (PCN: 1)
classes: []          # only these object classes, e.g. [Car, Van]; empty = all
queue_size: 5        # sweeps / track arrays kept while matching stamps
max_points: 500000   # sweeps with more points are rejected as malformed
