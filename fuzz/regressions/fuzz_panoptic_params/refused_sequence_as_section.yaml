knn: [k, 3]
