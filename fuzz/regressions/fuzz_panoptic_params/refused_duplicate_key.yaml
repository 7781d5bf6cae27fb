backend: bfs
backend: smac
