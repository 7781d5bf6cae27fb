? height: 64
: 1
