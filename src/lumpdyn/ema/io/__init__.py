"""FRF, time-data and geometry files: UFF (58, 55, 15/18/82), CSV/NPZ tables, points files."""
