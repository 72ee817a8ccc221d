"""The report's damping comparison (report.damping_section): Test 4's identified damping beside the models'."""

from lumpdyn.report.build import build_report
from lumpdyn.vehicles import build


def test_report_shows_the_damping_comparison():
    rep = build_report(build())
    assert "Damping against Test 4" in rep.sections
    for words in ("Test 4, identified", "thesis model, ASSUMED oil damping", "short-hole coil-over",
                  "strut friction 2 N"):
        assert words in rep.html
    assert "43.84" in rep.html  # Test 4's pitch damping [%], from test4_modes.json
