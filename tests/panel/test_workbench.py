"""The basket's uploads: kept only when the library reads them as FRFs, only inside the project folder,
capped in size; a bad one is one line and the basket keeps what it had."""

from __future__ import annotations

import base64

import numpy as np
import pytest

from lumpdyn.errors import InputError
from lumpdyn.panel import workbench


def _data(raw: bytes) -> str:
    return "data:application/octet-stream;base64," + base64.b64encode(raw).decode()


@pytest.fixture(scope="module")
def frf():
    from lumpdyn.ema.synthetic import synthetic_frf

    f = np.arange(0.5, 10.0, 0.05)
    phi = np.array([[1.0, 0.3], [0.5, -1.0], [0.2, 0.8]])
    data, _ = synthetic_frf(f, np.array([2.0, 5.0]), np.array([0.02, 0.03]), phi, phi[:1], noise=0.0, seed=1,
                            outputs=("1+Z", "2+Z", "3+Z"), references=("1+Z",))  # fmt: skip
    return data


def test_good_uploads_are_kept_and_bad_ones_leave_the_basket_as_it_was(tmp_path, frf):
    from lumpdyn.ema.io.read import read_frf
    from lumpdyn.ema.io.tabular import write_frf_npz
    from lumpdyn.ema.io.uff import write_uff58

    write_uff58(tmp_path / "a.uff", frf, coherence=False)
    write_frf_npz(tmp_path / "b.npz", frf)
    proj = tmp_path / "proj"
    raw = (tmp_path / "a.uff").read_bytes()
    assert workbench.add_upload(proj, "a.uff", _data(raw)) == "a.uff"
    assert (proj / "basket" / "a.uff").read_bytes() == raw
    assert read_frf(proj / "basket" / "a.uff").outputs == read_frf(tmp_path / "a.uff").outputs
    assert workbench.add_upload(proj, "../../b.npz", _data((tmp_path / "b.npz").read_bytes())) == "b.npz"
    assert workbench.basket(proj) == ["a.uff", "b.npz"]
    bad = [("cut.uff", raw[: len(raw) // 2], "truncated"), ("empty.uff", b"", "empty"),
           ("x.pkl", raw, "not an FRF file"), ("junk.npz", b"PK\x03\x04junk", "junk.npz")]
    for name, data, words in bad:
        with pytest.raises(InputError, match=words) as e:
            workbench.add_upload(proj, name, _data(data))
        assert "\n" not in str(e.value) and str(proj) not in str(e.value)
    with pytest.raises(InputError, match="not a file"):
        workbench.add_upload(proj, "c.uff", "no comma here")
    assert workbench.basket(proj) == ["a.uff", "b.npz"]
    assert sorted(p.name for p in (proj / "basket").iterdir()) == ["a.uff", "b.npz"]  # no temporary left


def test_uploads_are_capped(tmp_path, monkeypatch):
    monkeypatch.setattr(workbench, "MAX_UPLOAD_BYTES", 1000)
    with pytest.raises(InputError, match="larger than"):
        workbench.add_upload(tmp_path, "big.uff", _data(b"x" * 2000))
    assert workbench.basket(tmp_path) == []


def test_identify_names_a_basket_file_only(tmp_path):
    with pytest.raises(InputError, match="not in the basket"):
        workbench.identify(tmp_path, "../secret.uff")
