bfs_radius_by_class: {car: 1.0, car: 2.0}
