: 0.5
backend: bfs
