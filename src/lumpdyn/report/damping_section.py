"""Report section: the models' damping against the only damping the thesis measured (Test 4)."""

from __future__ import annotations

from lumpdyn.report.html import Section

#: the motions of the comparison, in its columns' order
MOTIONS = ("bounce", "pitch", "roll")


def damping_section() -> Section:
    """A small table of damping ratios [%]: Test 4's identified ones and each model's
    (:func:`lumpdyn.updating.discriminators.damping_comparison`)."""
    from lumpdyn.updating.discriminators import damping_comparison

    s = Section("Damping against Test 4", "damping")
    rows = [(r["source"], *(None if r["damping_ratio"][m] is None else 100 * r["damping_ratio"][m] for m in MOTIONS))
            for r in damping_comparison()]  # fmt: skip
    s.table(("source", "bounce zeta [%]", "pitch zeta [%]", "roll zeta [%]"), rows,
            "Damping ratios, Test 4's configuration (chassis, both bars; the friction row without bars)")
    s.note("Test 4 (20 N, shaker fixed) is the only test whose damping the thesis identified. No model reaches its "
           "0.6 % bounce; strut friction at Test 4's force reaches its pitch damping. docs/updating.md derives "
           "each row.")  # fmt: skip
    return s
