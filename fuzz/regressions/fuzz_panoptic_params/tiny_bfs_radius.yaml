backend: bfs
cell_size: .03443
bfs_radius: 3.01e-30
