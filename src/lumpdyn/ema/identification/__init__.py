"""Modal identification: pLSCF poles, stabilization, noise-aware selection, NLS refinement, LSFD."""
