"""Writers' common ground: products as bytes made through stream writers, figures as PNG bytes.

Every writer of the library takes a path or a stream (``lumpdyn._files.write_atomic`` writes to a
stream directly), so a product is made in memory with :func:`to_bytes` and written by the front end
once every product is made (nothing half-written).
"""

from __future__ import annotations

import io


def to_bytes(writer, *args, **kwargs) -> bytes:
    """What ``writer(stream, *args, **kwargs)`` writes to a binary stream, as bytes."""
    buf = io.BytesIO()
    writer(buf, *args, **kwargs)
    return buf.getvalue()


def figure_png(fig, dpi: int = 100) -> bytes:
    """PNG bytes of a matplotlib figure, which is then closed."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=dpi)
    finally:
        plt.close(fig)
    return buf.getvalue()
