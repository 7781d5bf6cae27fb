base: hdl64
height: 64
height: 32
