base: hdl64
width: {w: 2048}
