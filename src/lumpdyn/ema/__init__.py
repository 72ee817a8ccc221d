"""Experimental modal analysis: FRF data and I/O, estimation, identification, correlation.

The public API, as :mod:`lumpdyn.fe` exports the kernel's::

    from lumpdyn.ema import read_frf, estimate_frf, identify, identify_picked, correlate
    frf = read_frf("test.uff")
    modes = identify(frf, band_hz=(1, 40))
    picked = identify_picked(frf, modes.poles[:2], band_hz=(1, 40))  # from given poles

Model-test correlation that needs the vehicle model lives one layer up, in
:mod:`lumpdyn.updating.correlation` (this layer never imports ``vehicles``).
"""

from lumpdyn._lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "correlate": ("Correlation", "ModePair", "correlate", "plot_mac", "rigid_interpolate"),
    "data": ("FRF_KINDS", "FRFData", "TimeData", "combine_frf"),
    "estimate": ("convert_frf", "estimate_frf", "frf_from_spectra", "spectra"),
    "io.geometry": ("Geometry", "read_points_csv", "thesis_points"),
    "identification.identify": ("IdentifiedModes", "IdentifyOptions", "identify"),
    "identification.picked": ("identify_picked", "stabilization_diagram"),
    "io.read": ("read_frf", "read_frf_files"),
    "io.textfrf": ("read_frf_table",),
    "io.uff": ("read_uff_frf", "read_uff_geometry", "read_uff_time", "write_uff55", "write_uff58"),
})
