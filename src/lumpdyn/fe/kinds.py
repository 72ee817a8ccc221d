"""The FRF kinds, in one list (no numpy: the command line's help reads it without the numerics)."""

#: response over force: displacement (m/N), velocity (m/s/N), acceleration (m/s^2/N)
FRF_KINDS = ("receptance", "mobility", "accelerance")
