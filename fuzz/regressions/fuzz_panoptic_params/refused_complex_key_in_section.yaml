backend: hdbscan
hdbscan:
  ? min_samples: 3
  : 1
