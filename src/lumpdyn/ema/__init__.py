"""Experimental modal analysis: FRF data and I/O, estimation, identification, correlation.

The public API, as :mod:`lumpdyn.fe` exports the kernel's::

    from lumpdyn.ema import read_frf, estimate_frf, identify, correlate
    frf = read_frf("test.uff")
    modes = identify(frf, band_hz=(1, 40))

Model-test correlation that needs the vehicle model lives one layer up, in
:mod:`lumpdyn.updating.correlation` (this layer never imports ``vehicles``).
"""

from lumpdyn.ema.correlate import Correlation, ModePair, correlate, plot_mac, rigid_interpolate
from lumpdyn.ema.data import FRF_KINDS, FRFData, TimeData, combine_frf
from lumpdyn.ema.estimate import convert_frf, estimate_frf, frf_from_spectra, spectra
from lumpdyn.ema.geometry import Geometry, read_points_csv, thesis_points
from lumpdyn.ema.identify import IdentifiedModes, identify
from lumpdyn.ema.io import read_frf, read_frf_files
from lumpdyn.ema.uff import read_uff_frf, read_uff_geometry, read_uff_time, write_uff55, write_uff58

__all__ = [
    "FRF_KINDS",
    "Correlation",
    "FRFData",
    "Geometry",
    "IdentifiedModes",
    "ModePair",
    "TimeData",
    "combine_frf",
    "convert_frf",
    "correlate",
    "estimate_frf",
    "frf_from_spectra",
    "identify",
    "plot_mac",
    "read_frf",
    "read_frf_files",
    "read_points_csv",
    "read_uff_frf",
    "read_uff_geometry",
    "read_uff_time",
    "rigid_interpolate",
    "spectra",
    "thesis_points",
    "write_uff55",
    "write_uff58",
]
