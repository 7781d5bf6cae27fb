base: hdl64
min_range: *nowhere
