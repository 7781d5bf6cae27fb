backend: bfs
cell_size: .0257
bfs_radius: 5.1
backend: bfs
cell_size: 4.25
bfs_radius: 3.01e-30
cell_size: .03443
