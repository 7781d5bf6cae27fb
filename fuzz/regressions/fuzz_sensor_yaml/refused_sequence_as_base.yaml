base: [hdl64]
