base: vlp16
min_range: &r 1.5
mount_height: *r
beam_elevations_deg: &b [15, 13, 11, 9, 7, 5, 3, 1, -1, -3, -5, -7, -9, -11, -13, -15]
