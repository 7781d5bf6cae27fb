[backend, bfs]: 1
