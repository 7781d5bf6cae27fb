base: hdl64
[height]: 64
