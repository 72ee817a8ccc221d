"""The progress-and-cancel protocol (lumpdyn.progress): counts, stages, snapshots, parts, the old
hooks, and a cancel made from another thread, as a server makes it."""

import threading
import warnings

import pytest

from lumpdyn.errors import Cancelled, LumpdynError
from lumpdyn.progress import Progress, as_progress


def test_counts_stages_and_the_snapshot_a_server_polls():
    seen = []
    p = Progress(description="sweep", on_change=lambda q: seen.append((q.done, q.current_stage)))
    p.start(8, unit="config")
    p.stage("solving")
    p.advance(3)
    p.advance(1)
    s = p.snapshot()
    assert (s["done"], s["total"], s["unit"], s["stage"], s["fraction"]) == (4, 8, "config", "solving", 0.5)
    assert s["cancelled"] is False and s["finished"] is False and s["elapsed_s"] >= 0
    p.finish()
    assert p.snapshot()["finished"] is True
    assert seen[:4] == [(0, ""), (0, "solving"), (3, "solving"), (4, "solving")]
    assert Progress().snapshot()["fraction"] is None  # total unknown


def test_cancel_from_another_thread_is_seen_at_the_next_check():
    p = Progress(description="sweep")
    p.start(4, unit="chunk")
    p.check()  # not cancelled: nothing happens
    t = threading.Thread(target=p.cancel)
    t.start()
    t.join()
    assert p.cancelled and p.snapshot()["cancelled"]
    p.advance(1)  # counting never raises ...
    with pytest.raises(Cancelled, match=r"sweep cancelled \(1 of 4 chunks done\)"):
        p.check()  # ... the check at a safe point does
    assert issubclass(Cancelled, LumpdynError)


def test_a_part_counts_as_its_share_of_the_parent_and_shares_the_cancel_token():
    parent = Progress()
    parent.start(10)
    parent.advance(2)
    child = parent.part(4)
    child.start(8)
    child.advance(2)
    assert parent.done == pytest.approx(3.0)  # 2 + 4 * 2/8
    child.stage("diagram")
    assert parent.current_stage == "diagram"
    child.close()  # the sub-call is over: its whole share is given
    assert parent.done == pytest.approx(6.0)
    parent.cancel()
    with pytest.raises(Cancelled):
        child.check()


def test_old_hooks_still_work_with_a_deprecation_warning():
    got = []
    with pytest.warns(DeprecationWarning, match="on_progress= is deprecated"):
        p = as_progress(None, legacy=got.append, legacy_name="on_progress")
    p.start(3)
    p.advance(1)
    p.update(2)  # tqdm's name
    assert got == [1, 2] and p.legacy
    bar = Progress()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert as_progress(None, legacy=bar.update, legacy_name="on_progress") is bar  # a Progress's own method
    with pytest.raises(TypeError):
        as_progress(object())
    with pytest.raises(TypeError):
        with pytest.warns(DeprecationWarning):
            as_progress(Progress(), legacy=got.append, legacy_name="step")


def test_the_command_line_bar_is_a_progress_and_silent_when_quiet():
    from lumpdyn._progress import progress

    with progress(5, "study", quiet=True, unit="config") as bar:
        assert isinstance(bar, Progress) and bar.total == 5 and bar.unit == "config"
        bar.update(2)
        assert bar.done == 2
