"""The units-label parser: quantities, SI factors and FRF kinds of the labels files write."""

import pytest

from lumpdyn.ema.io._units import STANDARD_GRAVITY as G0, UnitsError, frf_units, lookup_unit, parse_units

IN, LBF = 0.0254, 4.4482216152605


@pytest.mark.parametrize("label, quantity, scale", [
    ("m", "displacement", 1.0), ("mm", "displacement", 1e-3), ("µm", "displacement", 1e-6), ("in", "displacement", IN),
    ("m/s", "velocity", 1.0), ("mm/s", "velocity", 1e-3), ("in/s", "velocity", IN),
    ("m/s^2", "acceleration", 1.0), ("M/S**2", "acceleration", 1.0), ("m/s²", "acceleration", 1.0),
    ("m/s2", "acceleration", 1.0), ("m/s/s", "acceleration", 1.0), ("m/sec2", "acceleration", 1.0),
    ("m s^-2", "acceleration", 1.0), ("cm/s^2", "acceleration", 1e-2), ("ft/s2", "acceleration", 0.3048),
    ("g", "acceleration", G0), ("G", "acceleration", G0), ("Gal", "acceleration", 1e-2),
    ("N", "force", 1.0), ("kN", "force", 1e3), ("lbf", "force", LBF), ("kgf", "force", G0),
    ("Pa", "pressure", 1.0), ("kPa", "pressure", 1e3), ("MPa", "pressure", 1e6), ("mPa", "pressure", 1e-3),
    ("N/m^2", "pressure", 1.0), ("psi", "pressure", LBF / IN**2),
    ("V", "voltage", 1.0), ("mV", "voltage", 1e-3),
    ("(1/N)*(m/s²)", "accelerance", 1.0), ("(1/N)*(m/s^2)", "accelerance", 1.0), ("m/s^2/N", "accelerance", 1.0),
    ("(m/s^2)/N", "accelerance", 1.0), ("m/s²/N", "accelerance", 1.0), ("g/N", "accelerance", G0),
    ("g/lbf", "accelerance", G0 / LBF), ("m s^-2 N^-1", "accelerance", 1.0),
    ("mm/N", "receptance", 1e-3), ("m/N", "receptance", 1.0), ("(mm/s)/N", "mobility", 1e-3),
    ("in/s/lbf", "mobility", IN / LBF), ("s", "time", 1.0), ("Hz", "frequency", 1.0), ("g/g", "ratio", 1.0),
])
def test_labels_give_quantity_and_si_factor(label, quantity, scale):
    u = parse_units(label)
    assert u.quantity == quantity and u.scale == pytest.approx(scale, rel=1e-12)


def test_dimensions_multiply_and_divide():
    assert parse_units("g²/Hz").dims == (2, -3, 0, 0)  # a PSD's units: no quantity, not an FRF
    assert parse_units("g²/Hz").quantity is None
    assert parse_units("(1/N)*(m/s²)").dims == parse_units("m/s^2").over(parse_units("N")).dims


@pytest.mark.parametrize("label", ["", "NONE", "none", "-", "  "])
def test_no_label(label):
    assert parse_units(label) is None and lookup_unit(label) == (None, 1.0)


@pytest.mark.parametrize("label, reason", [
    ("furlong/fortnight2", "'furlong' is not a known unit"), ("bananas", "'bananas' is not a known unit"),
    ("m/(s", "unbalanced brackets"), ("m//s", "unexpected '/'"), ("2 m", "number 2"), ("Ratio", "'Ratio'"),
    ("MN", "'MN' is not a known unit"),  # mega- or an upper-case milli-newton: refused, not guessed
])
def test_unknown_labels_are_refused_naming_the_label(label, reason):
    with pytest.raises(UnitsError) as exc:
        parse_units(label)
    assert repr(label.strip()) in str(exc.value) and reason in str(exc.value)
    assert lookup_unit(label) is None


@pytest.mark.parametrize("num, den, kind, scale", [
    ("g", "N", "accelerance", G0), ("m/s2", "N", "accelerance", 1.0), ("(1/N)*(m/s²)", None, "accelerance", 1.0),
    ("g/N", "NONE", "accelerance", G0), ("mm/s", "kN", "mobility", 1e-6), ("mm", "N", "receptance", 1e-3),
    ("m/s^2", "lbf", "accelerance", 1 / LBF), ("m/s2", "m/s2", "transmissibility", 1.0),
    ("g", "m/s^2", "transmissibility", G0), ("NONE", "NONE", None, 1.0), ("NONE", "N", None, 1.0),
    ("m/s^2", None, "accelerance", 1.0),  # a response over an unlabelled force
])
def test_frf_kind_follows_from_the_ratio(num, den, kind, scale):
    k, s, _ = frf_units(num, den)
    assert k == kind and s == pytest.approx(scale, rel=1e-12)


@pytest.mark.parametrize("num, den, needle", [("V", "N", "voltage over force"), ("Pa", "N", "pressure over force"),
                                              ("g²/Hz", None, "not a response"), ("m/s2", "V", "not a response")])
def test_ratios_that_are_not_frfs_are_refused(num, den, needle):
    with pytest.raises(UnitsError, match=needle):
        frf_units(num, den)


@pytest.mark.parametrize("unit, volts_per_si, quantity", [
    ("mV/g", 1e-3 / G0, "acceleration"), ("mV/(m/s^2)", 1e-3, "acceleration"), ("V/(m/s²)", 1.0, "acceleration"),
    ("mV/N", 1e-3, "force"), ("V/lbf", 1 / LBF, "force"), ("mV/(mm/s)", 1.0, "velocity"), ("mV/um", 1e3, "displacement"),
])
def test_channel_sensitivities_through_the_same_parser(unit, volts_per_si, quantity):
    from lumpdyn.ema.io.tabular import sensitivity_si

    v, q = sensitivity_si(1.0, unit)
    assert q == quantity and v == pytest.approx(volts_per_si, rel=1e-12)


@pytest.mark.parametrize("unit", ["mV", "g/N", "mV/Pa", "pC/N", "mV/bananas"])
def test_sensitivities_that_are_not_volts_per_measured_quantity(unit):
    from lumpdyn.ema.io.tabular import sensitivity_si
    from lumpdyn.errors import InputError

    with pytest.raises(InputError, match="unknown sensitivity unit"):
        sensitivity_si(1.0, unit)
