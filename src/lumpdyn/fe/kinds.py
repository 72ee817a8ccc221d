"""The FRF kinds, in one list (no numpy: the command line's help reads it without the numerics)."""

#: response over force: displacement (m/N), velocity (m/s/N), acceleration (m/s^2/N)
FRF_KINDS = ("receptance", "mobility", "accelerance")

#: a motion over the same motion of a base (road input): a kind of FRF files and of
#: :func:`lumpdyn.vehicles.dynamics.frf.road_frf`, identified as an accelerance (:func:`lumpdyn.ema.data.kind_read_as`)
TRANSMISSIBILITY = "transmissibility"
