labels: {0: unlabeled, 10: car, 40: road}
learning_map: {0: 0, 10: 1, 40: 2}
learning_map_inv: {0: 0, 1: 10, 2: 40}
learning_ignore: {0: true, 1: false, 2: false}
things: {1: car}
