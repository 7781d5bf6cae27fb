&l labels: {0: unlabeled}
*l : {0: x}
