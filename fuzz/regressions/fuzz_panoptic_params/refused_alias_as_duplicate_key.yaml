&b backend: bfs
*b : smac
