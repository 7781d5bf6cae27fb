knn:
  k: 3
  k: 5
