"""Parametric studies, sweeps, Monte-Carlo and Sobol, mode tracking, result store, executors (serial, Dask)."""
