&h height: 64
*h : 32
