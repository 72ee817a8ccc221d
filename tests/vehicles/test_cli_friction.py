"""`lumpdyn modal --model physical --friction N --amplitude M|--force N` (cli/modal_friction.py)."""

import json

import pytest


def test_modal_friction_json(cli):
    rc, out, err = cli("modal", "--model", "physical", "--friction", "2", "--amplitude", "0.01", "--json")
    assert rc == 0, err
    obj = json.loads(out)
    assert obj["config"]["model"] == "physical" and obj["friction_n"] == 2.0
    assert len(obj["modes"]) == 3
    reached = [m for m in obj["modes"] if m["reached"]]
    assert reached and all(m["amplitude_m"] == pytest.approx(0.01, rel=0.02) for m in reached)


@pytest.mark.parametrize("args, words", [
    (("--friction", "-1"), "--friction"),
    (("--friction", "2", "--amplitude", "0"), "--amplitude"),
    (("--model", "nonsense"), "unknown model"),
])
def test_bad_friction_input(cli, args, words):
    rc, out, err = cli("modal", *args)
    assert rc == 2 and words in err and "Traceback" not in err
