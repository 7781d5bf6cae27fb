backend: *nowhere
