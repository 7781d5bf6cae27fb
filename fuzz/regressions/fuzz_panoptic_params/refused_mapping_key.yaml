{backend: bfs}: smac
