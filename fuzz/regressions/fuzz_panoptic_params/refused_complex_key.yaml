? backend: hdbscan
: 0.25
