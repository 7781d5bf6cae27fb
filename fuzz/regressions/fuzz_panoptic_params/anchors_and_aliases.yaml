backend: bfs
cell_size: &c 0.5
bfs_radius: *c
knn: &k {k: 5, window: 5}
