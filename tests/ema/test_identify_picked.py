"""Identification from given poles (issue 18 item 4): ``identify_picked`` against ``identify``, and
``IdentifyOptions``, the options object of both."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from lumpdyn.ema.identification.identify import IdentifyOptions, identify
from lumpdyn.ema.identification.picked import (
    diagram_poles,
    identify_picked,
    poles_from,
    stabilization_diagram,
)
from lumpdyn.ema.synthetic import car_like
from lumpdyn.errors import InputError
from lumpdyn.fe.modes import mac

ORDER = 80


@pytest.fixture(scope="module")
def case():
    frf, truth = car_like("full")
    opts = IdentifyOptions(max_order=ORDER)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        modes = identify(frf, options=opts)
    assert len(modes) >= 6  # the car-like set's modes (8 made; the two close hop pairs at this order)
    return frf, truth, opts, modes


def _same(a: dict, b: dict, tol=1e-9):
    """Every number of two to_dict()s within ``tol`` (relative to 1), every other value equal."""
    assert a.keys() == b.keys()
    for k in a:
        if isinstance(a[k], dict):
            _same(a[k], b[k], tol)
        elif isinstance(a[k], list) and a[k] and isinstance(a[k][0], (dict, list, float)):
            assert len(a[k]) == len(b[k]), k
            for x, y in zip(a[k], b[k]):
                _same({"v": x}, {"v": y}, tol) if not isinstance(x, dict) else _same(x, y, tol)
        elif isinstance(a[k], float):
            assert abs(a[k] - b[k]) <= tol * max(1.0, abs(a[k])), (k, a[k], b[k])
        else:
            assert a[k] == b[k], k


def test_the_poles_identify_selects_give_its_modes(case):
    frf, _, opts, modes = case
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        picked = identify_picked(frf, modes.poles, opts)  # its own diagram: the one identify drew
    assert np.array_equal(picked.diagram.poles.pole, modes.diagram.poles.pole)
    _same(modes.to_dict(), picked.to_dict())
    assert np.allclose(picked.shapes, modes.shapes, rtol=0, atol=1e-9)
    assert np.allclose(picked.mpc, modes.mpc, rtol=0, atol=1e-9)
    assert np.allclose(picked.mpd_deg, modes.mpd_deg, rtol=0, atol=1e-9)
    assert np.allclose(picked.synthesis_correlation, modes.synthesis_correlation, rtol=0, atol=1e-9)
    # the same poles as frequencies and damping ratios
    again = identify_picked(frf, None, opts, frequency_hz=modes.frequency_hz, damping_ratio=modes.damping_ratio,
                            diagram=modes.diagram)  # fmt: skip
    _same(modes.to_dict(), again.to_dict())


def _share(modes, frf, k) -> float:
    """Share of the FRFs' energy over the band that mode ``k`` of the fit carries alone [-]."""
    from dataclasses import replace

    from lumpdyn.ema.identification.lsfd import synthesize

    fit = modes.lsfd
    one = replace(fit, poles=fit.poles[k:k + 1], residues=fit.residues[..., k:k + 1], lower=0 * fit.lower,
                  upper=0 * fit.upper)  # fmt: skip
    on = frf.frequency_hz > 0
    return float(np.sum(np.abs(synthesize(one, frf.frequency_hz[on])) ** 2) / np.sum(np.abs(frf.frf[..., on]) ** 2))


#: a mode left out that carries less than this share of the response ...
SMALL_SHARE = 0.02
#: ... leaves the shapes of the modes more than this many half-power bandwidths away from it
APART_BANDWIDTHS = 5.0


def test_one_pole_fewer_gives_one_mode_fewer_and_the_same_shapes(case):
    """Every pole left out in turn: one mode fewer, the others' frequencies unchanged.  The shapes are
    fitted together (one least-squares fit over the band, as Test.Lab's LSFD), so what a left-out mode
    explained is taken up by the others: a mode that carries little of the response (< 2 % of its
    energy) leaves the shapes of the modes it does not overlap (> 5 half-power bandwidths away) at
    MAC > 0.99; its close neighbour, or every mode where a dominant one is left out, is bent."""
    frf, _, opts, modes = case
    tested = 0
    for drop in range(len(modes)):
        keep = np.delete(np.arange(len(modes)), drop)
        fewer = identify_picked(frf, modes.poles[keep], opts, diagram=modes.diagram)
        assert len(fewer) == len(modes) - 1
        assert np.array_equal(fewer.frequency_hz, modes.frequency_hz[keep])
        if _share(modes, frf, drop) >= SMALL_SHARE:
            continue
        width = 2 * np.maximum(modes.damping_ratio * modes.frequency_hz, (modes.damping_ratio * modes.frequency_hz)[drop])
        apart = np.abs(modes.frequency_hz - modes.frequency_hz[drop]) / width > APART_BANDWIDTHS
        m = np.diag(mac(fewer.shapes, modes.shapes[:, keep]))
        assert np.all(m[apart[keep]] > 0.99), (drop, m)
        tested += int(apart[keep].sum())
    assert tested >= 2 * len(modes)  # the claim was checked on many pairs, not on none


def test_the_true_poles_give_the_true_shapes(case):
    """Physics: the synthetic set's own poles, given, give shapes of MAC > 0.99 with the shapes it was
    made from, and frequencies and damping exactly those poles'."""
    frf, truth, opts, modes = case
    lam = poles_from(truth.frequency_hz, truth.damping_ratio)
    assert np.allclose(np.abs(lam) / (2 * np.pi), truth.frequency_hz, rtol=1e-12)
    assert np.allclose(-lam.real / np.abs(lam), truth.damping_ratio, rtol=1e-12)
    res = identify_picked(frf, lam, opts, diagram=modes.diagram)
    assert np.allclose(res.frequency_hz, truth.frequency_hz, rtol=1e-12)
    assert np.all(np.diag(mac(res.shapes, truth.shapes)) > 0.99), np.diag(mac(res.shapes, truth.shapes))
    assert np.all(res.mpc > 0.9)


def test_diagram_poles_by_index_and_by_order_and_rank(case):
    frf, _, opts, modes = case
    d = modes.diagram
    top = int(d.poles.orders[-1])
    at = np.flatnonzero((d.order == top) & (d.status == "s"))
    assert at.size >= 3
    chosen = at[:3]
    res = identify_picked(frf, None, opts, diagram=d, diagram_index=chosen)
    assert np.array_equal(res.selection.index, chosen[np.argsort(d.frequency_hz[chosen], kind="stable")])
    assert set(res.poles.tolist()) == set(d.poles.pole[chosen].tolist())
    ranks = [int(np.searchsorted(np.sort(d.frequency_hz[d.order == top]), d.frequency_hz[i])) for i in chosen]
    assert np.array_equal(diagram_poles(d, order=[top] * 3, rank=ranks), d.poles.pole[chosen])
    with pytest.raises(InputError, match="order"):
        diagram_poles(d, order=top + 1, rank=0)
    with pytest.raises(InputError, match="out of range"):
        diagram_poles(d, [len(d.poles.pole)])


def test_bad_poles_are_one_line_each(case):
    frf, _, opts, modes = case
    d = modes.diagram
    for poles, words in (([-1 + 2j * np.pi * 500], "outside the band"), ([1 + 20j], "stable"),
                         ([modes.poles[0]] * 2, "twice"), ([np.nan + 1j], "finite")):  # fmt: skip
        with pytest.raises(InputError, match=words):
            identify_picked(frf, poles, opts, diagram=d)
    with pytest.raises(InputError, match="one way"):
        identify_picked(frf, modes.poles, opts, diagram=d, diagram_index=[0])
    with pytest.raises(InputError, match="damping"):
        poles_from([10.0], [1.5])
    empty = identify_picked(frf, [], opts, diagram=d)
    assert len(empty) == 0 and empty.message and empty.to_dict()["modes"] == []


def test_identify_options_object_equals_the_keywords():
    frf, _ = car_like("body")
    opts = IdentifyOptions(band_hz=(0.5, 8.0), max_order=40, method="clusters", rig_frequencies_hz=(2.0,))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        a = identify(frf, (0.5, 8.0), 40, method="clusters", rig_frequencies_hz=(2.0,)).to_dict()
        b = identify(frf, options=opts).to_dict()
        c = identify(frf, opts).to_dict()
        d = identify(frf, options=IdentifyOptions(max_order=10), band_hz=(0.5, 8.0), max_order=40,
                     method="clusters", rig_frequencies_hz=(2.0,)).to_dict()  # keywords replace fields
    assert a == b == c == d
    assert a["max_order"] == 40 and a["band_hz"] == [0.5, 8.0]
    with pytest.raises(TypeError, match="unexpected keyword argument 'max_ordre'"):
        identify(frf, max_ordre=40)
    assert IdentifyOptions(max_order=40).key() == IdentifyOptions(max_order=40).key()
    assert IdentifyOptions(max_order=40).key() != IdentifyOptions(max_order=41).key()
    assert len(IdentifyOptions.__dataclass_fields__) == 16  # identify's options but its progress hooks
    # stabilization_diagram is identify's diagram for the same options
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        full = identify(frf, options=opts)
    assert np.array_equal(stabilization_diagram(frf, opts).poles.pole, full.diagram.poles.pole)


def test_two_acquisitions_sharing_points_give_identify_modes():
    """Stacked acquisitions with shared points (the merge of their residues, the cross-check): the
    same preparation, so the same modes as identify to 1e-9."""
    from lumpdyn.ema.hard_sets import hard_case

    case = hard_case("roving", seed=3)
    sets = list(case.acquisitions)
    opts = IdentifyOptions(band_hz=case.band_hz, max_order=60)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        modes = identify(sets, options=opts)
        picked = identify_picked(sets, modes.poles, opts, diagram=modes.diagram)
    assert modes.shared_points and picked.shared_points == modes.shared_points
    assert len(modes) >= 2
    _same(modes.to_dict(), picked.to_dict())
