"""The JSON API of the panel: ``/api/COMMAND`` fields (the CLI's long option names) -> a run call's dict.

Every command here answers with the ``to_dict()`` of the workflow run call the CLI calls, so that
``GET /api/modal?front=gold`` is what ``lumpdyn modal --front gold --json`` prints.  Fields arrive as
strings (query or form); repeatable options (``set``, ``damping``) may be given several times.  A bad
field is one :class:`~lumpdyn.errors.InputError` line naming the option as the CLI does.
"""

from __future__ import annotations

from pathlib import Path

from lumpdyn.errors import InputError

#: model options of ``lumpdyn modal`` (cli.vehicle_options) -> Setup [model] keys
MODEL_FIELDS = {"body": "body", "arb": "arb", "front": "front", "rear": "rear", "tyre": "tyre", "dh": "dh_m",
                "ride-height": "ride_height", "strut": "strut", "stiffness": "stiffness_source"}  # fmt: skip
#: choices the CLI lower-cases (``type=str.lower``)
LOWER = ("arb", "front", "rear", "strut", "stiffness", "ride-height")
TRUE = ("", "1", "true", "yes", "on")
FALSE = ("0", "false", "no", "off")


def _flag(name: str, value: str) -> bool:
    v = str(value).strip().lower()
    if v in TRUE:
        return True
    if v in FALSE:
        return False
    raise InputError(f"--{name} {value!r}: a flag takes true or false")


def _one(fields: dict, name: str):
    """The single value of field ``name`` (None where absent); given twice is refused."""
    v = fields.get(name)
    if isinstance(v, (list, tuple)):
        if len(v) > 1:
            raise InputError(f"--{name} given {len(v)} times; it takes one value")
        v = v[0] if v else None
    return v


def _many(fields: dict, name: str) -> list:
    v = fields.get(name)
    if v is None:
        return []
    return [str(x) for x in v] if isinstance(v, (list, tuple)) else [str(v)]


def _inside(project: Path | None, value: str, name: str) -> Path:
    """A file the request names: only inside the project folder (never a path outside it)."""
    if project is None:
        raise InputError(f"--{name} {value}: files are read from the project folder only, and there is none")
    root = Path(project).resolve()
    p = (root / value).resolve()
    if root != p and root not in p.parents:
        raise InputError(f"--{name} {value}: outside the project folder")
    if not p.is_file():
        raise InputError(f"--{name} {value}: no such file in the project folder")
    return p


def _parse_items(items: list, name: str, unit: str) -> dict:
    """``NAME=VALUE`` fields, checked as the CLI checks ``--set`` (one reader: workflows.setup)."""
    from lumpdyn.workflows.setup import parse_values

    return parse_values(items, f"--{name}", unit)


def setup_from_fields(fields: dict, project: Path | None = None, modes=None):
    """The :class:`~lumpdyn.workflows.setup.Setup` the model fields name (as ``setup_from_args`` does
    for the command line: ``config`` first, model options replace its keys, ``set`` after its ``[set]``)."""
    from dataclasses import replace

    from lumpdyn.workflows.setup import Setup, read_setup

    setup = Setup()
    config = _one(fields, "config")
    if config:
        setup = read_setup(_inside(project, config, "config"))
    keys = {}
    for name, key in MODEL_FIELDS.items():
        v = _one(fields, name)
        if v is None:
            continue
        if name == "body":
            if _flag(name, v):
                keys[key] = True
            continue
        if name == "dh":
            try:
                v = float(v)
            except ValueError:
                raise InputError(f"--dh {v!r}: not a number of metres") from None
        elif name in LOWER:
            v = str(v).lower()
        keys[key] = v
    if "dh_m" in keys and "ride_height" in keys:
        raise InputError("argument --ride-height: not allowed with argument --dh")
    values = _parse_items(_many(fields, "set"), "set", "")
    damping = _parse_items(_many(fields, "damping"), "damping", " of N s/m")
    rig_point = _one(fields, "rig-point") or setup.model.rig_point
    if rig_point is not None and str(rig_point) not in ("9", "10"):
        raise InputError(f"argument --rig-point: invalid choice: {rig_point!r} (choose from '9', '10')")
    model = replace(setup.model, config={**setup.model.config, **keys}, values={**setup.model.values, **values},
                    damping={**setup.model.damping, **damping}, rig_point=rig_point)  # fmt: skip
    solution = setup.solution if modes is None else replace(setup.solution, modes=modes)
    return replace(setup, model=model, solution=solution)


MODAL_FIELDS = (*MODEL_FIELDS, "modes", "set", "config", "rig-point", "sensors", "damped", "damping")


def _check_fields(command: str, fields: dict, known) -> None:
    other = [k for k in fields if k not in known and k != "token"]
    if other:
        raise InputError(f"{command}: unrecognized arguments: --{other[0]}")


def modal(fields: dict, project: Path | None = None):
    """``lumpdyn modal``: the :class:`~lumpdyn.workflows.model.ModalRun` (or ``DampedRun`` with ``damped``)."""
    from lumpdyn.workflows.model import run_damped, run_modal

    _check_fields("modal", fields, MODAL_FIELDS)
    modes = _one(fields, "modes")
    if modes is not None:
        try:
            modes = int(modes)
        except ValueError:
            raise InputError(f"argument --modes: invalid int value: {modes!r}") from None
        if modes < 1:
            raise InputError(f"--modes must be at least 1, got {modes}")
    damped = _flag("damped", _one(fields, "damped")) if _one(fields, "damped") is not None else False
    sensors = _one(fields, "sensors")
    if sensors and sensors not in ("test1", "test3"):
        sensors = str(_inside(project, sensors, "sensors"))
    setup = setup_from_fields(fields, project, modes=modes)
    if setup.model.damping and not damped:
        raise InputError("--damping changes the damped analysis only; add --damped")
    return (run_damped if damped else run_modal)(setup, sensors or None), setup


def parameters(fields: dict, project: Path | None = None):
    """``lumpdyn sweep --list-parameters``'s list for the model the fields name."""
    from lumpdyn.workflows.model import run_parameters

    _check_fields("parameters", fields, (*MODEL_FIELDS, "set", "config", "rig-point"))
    setup = setup_from_fields(fields, project)
    return run_parameters(setup), setup


IDENTIFY_FIELDS = ("files", "order", "select", "damping-max", "min-mpc", "rig-tolerance", "method")
#: library words of identify's messages -> the CLI's option (as ``lumpdyn ema identify`` rewords them)
IDENTIFY_WORDS = (("the upper bound of damping_range", "--damping-max"),)


def _number(fields, name, default, kind=float):
    v = _one(fields, name)
    if v is None:
        return default
    try:
        return kind(v)
    except (TypeError, ValueError):
        raise InputError(f"argument --{name}: invalid {kind.__name__} value: {v!r}") from None


def ema_identify(fields: dict, project: Path | None = None):
    """``lumpdyn ema identify FILE... --json`` of basket files (``files``: names in the project's basket,
    uploaded with the request as multipart ``files``)."""
    import warnings

    from lumpdyn.panel import workbench
    from lumpdyn.workflows.ema import MIN_MPC, run_identify

    _check_fields("ema identify", fields, IDENTIFY_FIELDS)
    names = _many(fields, "files")
    if not names:
        raise InputError("ema identify: the following arguments are required: FILE (upload it as 'files')")
    if project is None:
        raise InputError("ema identify: files are read from the project folder only, and there is none")
    for n in names:
        if n not in workbench.basket(project):
            raise InputError(f"{n}: not in the basket")
    order = _number(fields, "order", 150, int)
    if order < 2:
        raise InputError(f"--order: {order} is too low (at least 2)")
    select = _one(fields, "select") or "auto"
    if select.strip().lower() != "auto":
        try:
            select = [float(x) for x in select.split(",") if x.strip()]
        except ValueError:
            raise InputError(f"--select {select}: give 'auto' or frequencies such as 1.6,2.5") from None
        if not select:
            raise InputError("--select: the selection is empty; give 'auto' or frequencies such as 1.6,2.5")
    else:
        select = "auto"
    damping_max = _number(fields, "damping-max", None)  # None: the library's "auto" range, as the CLI's default
    if damping_max is not None and not 0 < damping_max < 100:
        raise InputError(f"--damping-max: {damping_max:g} % is not a damping ratio between 0 and 100 %")
    min_mpc = _number(fields, "min-mpc", MIN_MPC)
    rig_pct = _number(fields, "rig-tolerance", 5.0)
    method = (_one(fields, "method") or "confirmed").lower()
    if method not in ("confirmed", "clusters"):
        raise InputError(f"argument --method: invalid choice: {method!r} (choose from 'confirmed', 'clusters')")
    from lumpdyn.ema.io.read import read_frf

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sets = [read_frf(workbench.basket_dir(project) / n) for n in names]
        run = run_identify(sets, None, order, min_mpc=min_mpc, rig_tolerance=rig_pct / 100.0, select=select,
                           damping_range="auto" if damping_max is None else (0.0, damping_max / 100.0),
                           method=method, fit_kind="auto", files=names)  # fmt: skip
    notes = list(run.result.warnings)
    for i, w in enumerate(notes):
        for lib, opt in IDENTIFY_WORDS:
            w = w.replace(lib, opt, 1)
        notes[i] = w
    return _Doc({**run.to_dict(), "warnings": notes, "rig_tolerance_pct": rig_pct}), None


class _Doc:
    """A JSON document already in its dict form (the CLI's additions to a run's dict)."""

    def __init__(self, doc: dict) -> None:
        self.doc = doc

    def to_dict(self) -> dict:
        return self.doc


#: the API's commands: name -> callable(fields, project) -> (result with to_dict(), Setup)
COMMANDS = {"modal": modal, "parameters": parameters, "ema/identify": ema_identify}


def run_command(command: str, fields: dict, project: Path | None = None):
    """Run API ``command``; returns ``(result, setup)``.  Unknown command: InputError."""
    fn = COMMANDS.get(command)
    if fn is None:
        raise InputError(f"no API command {command!r}; commands are {', '.join(COMMANDS)}")
    return fn(fields, project)
