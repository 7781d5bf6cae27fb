knn: &m {k: 3}
hdbscan: *m
