"""Solutions of a model (LUPOS "Solution"): the reduced system, static, real and complex modal, FRF, diagnostics, parametric systems."""
