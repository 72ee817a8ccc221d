"""`lumpdyn modal` / `scale` tables: deliberate naming differences marked, references in JSON, columns fit."""

import json
import subprocess
import sys


def lumpdyn(*argv):
    p = subprocess.run([sys.executable, "-m", "lumpdyn.cli.main", *map(str, argv)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_rear_bar_rows_named_differently_on_purpose_are_marked():
    out = lumpdyn("modal", "--arb", "rear")
    rows = [line for line in out.splitlines() if line.strip()[:1].isdigit()]
    marked = [r for r in rows if " * " in r or r.rstrip().endswith("*")]
    assert len(marked) == 2 and all("rear hop" in r for r in marked)
    assert "docs/vehicle.md" in out.splitlines()[-1]
    assert not any("*" in line for line in lumpdyn("modal").splitlines())  # nominal: names agree


def test_modal_json_carries_the_thesis_reference():
    doc = json.loads(lumpdyn("modal", "--arb", "rear", "--json"))
    ref = doc["reference"]
    assert ref["table"] == "Table 4.5.1" and len(ref["frequency_hz"]) == len(ref["description"])
    m7 = doc["modes"][6]
    assert m7["thesis_frequency_hz"] == ref["frequency_hz"][6]
    assert m7["thesis_description"] == "Rear suspensions out-of-phase" and m7["named_differently_on_purpose"]
    assert sum(m.get("named_differently_on_purpose", False) for m in doc["modes"]) == 2


def test_format_table_sizes_columns_to_content():
    from lumpdyn.workflows.files import format_table

    text = format_table(["mode", "f [Hz]", "label"], [[1, 1.582, "bounce"], [12, 12078.225, "other"]],
                        ["d", ".3f", ""])
    lines = text.splitlines()
    ends = {line.index(v) + len(v) for line, v in zip(lines, ("f [Hz]", "1.582", "12078.225"))}
    assert len(ends) == 1  # one right edge for the whole column, however wide its widest cell


def test_modal_table_stays_aligned():
    out = lumpdyn("modal", "--body", "--arb", "both")
    rows = [line for line in out.splitlines() if line.strip()[:1].isdigit()]
    head = next(line for line in out.splitlines() if line.startswith("mode "))
    end = head.index("f [Hz]") + len("f [Hz]")
    assert all(r[end - 1] != " " and (len(r) == end or r[end] == " ") for r in rows)


def test_scale_headers_are_not_cut():
    out = lumpdyn("scale")
    assert "Toyota 4Runner 1987" in out
