: 64
base: hdl64
