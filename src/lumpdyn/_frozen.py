"""A read-only dict that pickles (``types.MappingProxyType`` does not), stdlib only.

Vehicle data and built models are sent to sweep workers (Dask), so their mappings must pickle.
"""

from __future__ import annotations


class FrozenDict(dict):
    """A ``dict`` whose contents cannot change after construction; pickles and copies."""

    __slots__ = ()

    def _readonly(self, *args, **kwargs):
        raise TypeError(f"{type(self).__name__} is read-only")

    __setitem__ = __delitem__ = _readonly
    clear = pop = popitem = setdefault = update = _readonly  # type: ignore[assignment]
    __ior__ = _readonly  # type: ignore[assignment]

    def __reduce__(self):
        return (type(self), (dict(self),))

    def __copy__(self):
        return self

    def __deepcopy__(self, memo):
        return self

    def __repr__(self) -> str:
        return f"{type(self).__name__}({dict.__repr__(self)})"
