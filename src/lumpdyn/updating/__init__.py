"""Test planning and model updating: from the model to a test plan, from the measured modes back.

Modules
-------
modes
    One mode format for model and test (``{"modes": [{"frequency_hz", "damping_ratio", "label",
    "shape": {"POINT+Z": [re, im]}}]}``), the thesis's sensor sets, a reader for mode files.
planning
    Shaker points ranked by normalised driving-point residues; sensors by effective independence.
sensitivity
    Model evaluations by parameter name (with the shaker rig re-attached) and analytic
    eigenvalue sensitivities from the parameter cells.
fit
    Bounded, regularised least-squares updating with MAC pairing and determinacy from the SVD.

See ``docs/updating.md``.
"""
