"""Issue 18, item 3: the ``ema identify`` entry is safe inside a server.  Two entries running at once
each say their own warnings (an order capped: at once, and once), and leave the process's warning
hook and filters as they found them (the entry used to swap ``warnings.showwarning`` inside
``catch_warnings``: the second block out put back the first one's hook and filters for good)."""

import threading
import time
import warnings

from lumpdyn._warnings import recorded
from lumpdyn.ema.hard_sets import hard_case
from lumpdyn.ema.identification import identify as identify_module
from lumpdyn.ema.identification.plscf import highest_order
from lumpdyn.ema.io.tabular import write_frf_npz
from lumpdyn.workflows.commands import command
from lumpdyn.workflows.options import parse


def test_two_concurrent_identify_entries_each_report_their_own_warnings(tmp_path, capsys, monkeypatch):
    cap = highest_order(181, 8)  # the high_order case: 181 lines, 8 outputs
    orders = {"a": 100000, "b": 5000}
    assert min(orders.values()) > cap
    paths = {}
    for seed, name in enumerate(orders, start=1):
        paths[name] = tmp_path / f"{name}.npz"
        write_frf_npz(paths[name], hard_case("high_order", seed=seed).acquisitions[0])
    a_inside, both_inside = threading.Event(), threading.Barrier(2, timeout=120)
    real = identify_module._diagram

    def diagram(frf, band, max_order, *rest):  # "a" in first, then "b"; both inside at once; "a" out first
        if threading.current_thread().name == "a":
            a_inside.set()
        both_inside.wait()
        if threading.current_thread().name == "b":
            time.sleep(0.5)
        return real(frf, band, max_order, *rest)

    monkeypatch.setattr(identify_module, "_diagram", diagram)
    hook, filters = warnings.showwarning, list(warnings.filters)
    c = command("ema identify")
    runs, errors = {}, []

    def entry(name):
        try:
            runs[name] = c.run(parse(c, [str(paths[name]), "--order", str(orders[name]), "--json"]))
        except BaseException as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    threads = [threading.Thread(target=entry, args=(n,), name=n) for n in orders]
    threads[0].start()
    assert a_inside.wait(120)
    threads[1].start()
    for t in threads:
        t.join(300)
    assert not errors, errors
    err = capsys.readouterr().err
    for name, order in orders.items():
        other = orders["b" if name == "a" else "a"]
        notes = runs[name].to_dict()["warnings"]
        assert len(notes) == 1 and f"order {cap} used" in notes[0] and str(order) in notes[0], notes
        assert str(other) not in notes[0]
        assert err.count(notes[0]) == 1, err  # said at once, by its own entry, and not again at the end
    assert warnings.showwarning is hook
    assert list(warnings.filters) == filters


def test_recorded_hands_each_thread_its_own_warnings():
    """lumpdyn._warnings.recorded: a warning goes to the block of the thread that raised it; the
    others go on to the hook that was there; the hook and filters are put back."""

    class Note(UserWarning):
        pass

    hook, filters = warnings.showwarning, list(warnings.filters)
    got = {"a": [], "b": []}
    inside = threading.Barrier(2, timeout=30)

    def work(name):
        with recorded(Note, lambda message, category: got[name].append(str(message))):
            inside.wait()
            for k in range(3):
                warnings.warn(f"{name} {k}", Note, stacklevel=1)  # one place: "always", not once
            inside.wait()

    threads = [threading.Thread(target=work, args=(n,)) for n in got]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    assert got == {"a": ["a 0", "a 1", "a 2"], "b": ["b 0", "b 1", "b 2"]}
    assert warnings.showwarning is hook and list(warnings.filters) == filters
    with warnings.catch_warnings(record=True) as seen:  # outside every block: shown as before
        warnings.simplefilter("always")
        with recorded(Note, lambda *a: None):
            warnings.warn("other", UserWarning, stacklevel=1)
        warnings.warn("after", Note, stacklevel=1)
    assert [str(w.message) for w in seen] == ["other", "after"]
