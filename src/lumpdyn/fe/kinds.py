"""The FRF kinds, in one list (no numpy: the command line's help reads it without the numerics)."""

#: response over force: displacement (m/N), velocity (m/s/N), acceleration (m/s^2/N)
FRF_KINDS = ("receptance", "mobility", "accelerance")

#: a motion over the same motion of a base (road input): a kind of FRF files and of
#: :func:`lumpdyn.vehicles.dynamics.frf.road_frf`, identified as an accelerance (:func:`lumpdyn.ema.data.kind_read_as`)
TRANSMISSIBILITY = "transmissibility"


def kind_power(kind: str) -> int:
    """The power of ``i w`` that turns a receptance into ``kind``: 0 receptance, 1 mobility, 2 accelerance.

    The one rule of every FRF-kind conversion (model FRFs, synthesis, LSFD, NLS, ``convert_frf``):
    ``H_kind = (i w) ** kind_power(kind) * H_receptance``.
    """
    try:
        return FRF_KINDS.index(kind)
    except ValueError:
        raise ValueError(f"unknown FRF kind {kind!r}; expected one of {', '.join(FRF_KINDS)}") from None


#: SI unit of each kind's values (transmissibility: a ratio)
KIND_UNITS = {"receptance": "m/N", "mobility": "m/s/N", "accelerance": "m/s^2/N", TRANSMISSIBILITY: "-"}
