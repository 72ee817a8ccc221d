"""The notes :func:`lumpdyn.ema.identification.identify.identify` adds to its result, and their warning class.

* Acquisitions identified together (thesis Tests 3 and 4: two accelerometer sets, one load cell)
  are refined each alone from the joint poles; a mode whose poles from two acquisitions differ by
  more than its half-power bandwidth ``2 zeta f_n`` is named (:func:`_cross_check`).
* Poles more damped than the damping range that recur over most model orders and stay put are
  named as likely modes the range leaves out (:func:`_beyond_damping`).

Each note is a plain string; ``identify`` warns with :class:`AcquisitionWarning` and keeps them in
``IdentifiedModes.warnings``.
"""

from __future__ import annotations

import numpy as np

from lumpdyn.ema.identification.nls import refine
from lumpdyn.ema.identification.select import _distinct, _median
from lumpdyn.errors import InputError


class AcquisitionWarning(UserWarning):
    """Acquisitions identified together disagree about a mode."""


class OrderWarning(UserWarning):
    """The model order asked for is more than the lines determine: warned before the work."""


def order_note(asked: int, used: int, n_lines: int) -> str:
    """The one line saying that the model order was capped."""
    return (f"model order {asked} is more than the {n_lines} lines of the band determine: "
            f"order {used} used")


#: poles more damped than the damping range are reported as a likely mode when a group of them
#: (neighbours within 10 % in frequency) recurs over this share of the model orders ...
BEYOND_SHARE = 0.5
#: ... and stays put: median deviations of frequency within this share of the group's half-power
#: bandwidth ``zeta f``, and of damping within this share of its damping.  The vehicle model's
#: 32-97 % damped body modes: 90 % of the orders, deviations 0; a 40 % pitch mode under 0.2-1 %
#: noise: 87-90 %, 0.01-0.04; groups of noise poles that recur as often scatter by 0.25-1.1
BEYOND_SCATTER = 0.1


def _beyond_damping(poles) -> list[str]:
    """A note where in-band poles more damped than the damping range recur over many orders and
    stay put (:data:`BEYOND_SHARE`, :data:`BEYOND_SCATTER`): likely modes the range leaves out (and
    without which the fit of the others drifts).  Empty otherwise."""
    found = _beyond_groups(poles)
    if not found:
        return []
    hi = 100 * poles.info["damping_range"][1]
    return [f"poles more damped than the damping range's upper bound ({hi:g} %) recur over most model "
            f"orders near {', '.join(found)}: if they are modes, raise the upper bound of damping_range"]


def recurring_beyond(poles) -> bool:
    """Whether poles beyond the damping range recur over :data:`BEYOND_SHARE` of the orders
    (stay put or not: two heavily damped modes whose bands overlap, with noise poles between,
    group as one scattered group): the default range is then widened, and the confirmation
    decides which are modes.  The real beam's heavily damped poles recur over 24-38 % of the
    orders; the heavy class's 44 and 60 % modes over 73-99 %."""
    return bool(_beyond_groups(poles, scatter=None))


def widened_note(poles, wide: float) -> list[str]:
    """The note of a default damping range widened to ``wide`` [-] because poles beyond its first
    upper bound recur (:func:`recurring_beyond` of the first diagram ``poles``)."""
    found = _beyond_groups(poles, scatter=None)
    hi = 100 * poles.info["damping_range"][1]
    return [f"poles more damped than {hi:g} % recur over most model orders near {', '.join(found)}: the "
            f"damping range was widened to {100 * wide:g} % (give the upper bound of damping_range to "
            f"set it)"]


def _beyond_groups(poles, scatter=BEYOND_SCATTER) -> list[str]:
    """``"F Hz (Z %)"`` of each group of poles beyond the damping range that recurs over
    :data:`BEYOND_SHARE` of the orders and stays within ``scatter`` (:data:`BEYOND_SCATTER`;
    None: any scatter)."""
    b = poles.info.get("beyond_damping")
    if not b or b["frequency_hz"].size == 0:
        return []
    lf = np.log(b["frequency_hz"])
    srt = np.argsort(lf)
    found = []
    for g in np.split(srt, np.flatnonzero(np.diff(lf[srt]) > 0.1) + 1):
        if _distinct(b["order"][g]) < BEYOND_SHARE * poles.orders.size:
            continue
        f, z = b["frequency_hz"][g], b["damping_ratio"][g]
        fm, zm = _median(f), _median(z)
        if scatter is None or (_median(np.abs(f - fm)) <= scatter * zm * fm
                               and _median(np.abs(z - zm)) <= scatter * zm):
            found.append(f"{fm:.3g} Hz ({100 * zm:.0f} %)")
    return found


def _cross_check(sets, sel, band, residuals):
    """Refine the identified poles on each acquisition alone (NLS from the joint poles) and compare.

    A mode whose poles from two acquisitions differ by more than its half-power bandwidth
    ``2 zeta f`` is described in the returned notes.
    """
    own = []
    for d in sets:
        try:
            r = refine(d, sel.pole, band, residuals=residuals)
            own.append((r.frequency_hz, r.damping_ratio))
        except InputError:
            own.append(None)
    names = [d.meta.get("source", f"acquisition {k + 1}") for k, d in enumerate(sets)]
    notes = []
    for a in range(len(sets)):
        for b in range(a + 1, len(sets)):
            if own[a] is None or own[b] is None:
                continue
            (fa, za), (fb, zb) = own[a], own[b]
            fm = 0.5 * (fa + fb)
            bw = (za + zb) * fm  # mean half-power bandwidth
            gap = np.abs(fa - fb)
            for k in np.flatnonzero(gap > bw):
                notes.append(f"mode near {fm[k]:.4g} Hz: {names[a]} {fa[k]:.4g} Hz and {names[b]} "
                             f"{fb[k]:.4g} Hz differ by {gap[k]:.3g} Hz, more than its half-power "
                             f"bandwidth {bw[k]:.3g} Hz")
    return notes
