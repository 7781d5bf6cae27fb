labels: {0: unlabeled, 10: car, 40: road}
learning_map: &m {0: 0, 10: 1, 40: 2}
learning_map_inv: {0: 0, 1: 10, 2: 40}
learning_ignore: {0: &t true, 1: &f false, 2: *f}
color_map: {0: &black [0, 0, 0], 10: *black, 40: [255, 0, 255]}
things: [1]
