"""The JSON API of the panel: ``/api/COMMAND[/SUB]`` fields -> what ``lumpdyn COMMAND --json`` prints.

Every command of the CLI is here, through the same declarations (:mod:`lumpdyn.workflows.commands`):
the fields (query, form or JSON; the CLI's long option names, or a positional argument's name;
strings, or lists for repeatable options; flags true/false) become the command's argument list, are
parsed by the CLI's own parser and run by the same entry, so that ``GET /api/modal?front=gold``
answers what ``lumpdyn modal --front gold --json`` prints, and a bad field is the CLI's one line.
Files named by a field are read and written inside the project folder only (an uploaded FRF file is
found in the project's basket); the paths answered are relative to it.
"""

from __future__ import annotations

from pathlib import Path

from lumpdyn.errors import InputError


def _inside(root: Path | None, value: str, name: str, kind: str) -> str:
    """A file a field names, inside the project folder (an input also in its basket); never outside."""
    if root is None:
        raise InputError(f"{name} {value}: files are read from the project folder only, and there is none")
    p = (root / value).resolve()
    if root != p and root not in p.parents:
        raise InputError(f"{name} {value}: outside the project folder")
    if kind == "in" and not p.exists():
        from lumpdyn.panel.workbench import basket_dir

        b = (basket_dir(root) / value).resolve()
        if b.parent == basket_dir(root).resolve() and b.is_file():
            return str(b)
        raise InputError(f"{name} {value}: no such file in the project folder")
    return str(p)


def _relative(obj, prefixes):
    """``obj`` with every string's project-folder prefix removed (paths as the request named them)."""
    if isinstance(obj, dict):
        return {k: _relative(v, prefixes) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_relative(v, prefixes) for v in obj]
    if isinstance(obj, str):
        for p in prefixes:
            if obj.startswith(p):
                return obj[len(p):]
    return obj


def _parsed(c, fields: dict, project):
    """``fields`` parsed by command ``c``'s parser, every file it names kept inside the project folder."""
    from lumpdyn.workflows.options import fields_argv, parse

    args = parse(c, ["--json", *fields_argv(c, fields)])
    root = Path(project).resolve() if project is not None else None
    for o in c.options:
        value = getattr(args, o.key, None)
        if not o.path or value in (None, "", [], ()):
            continue
        shown = (o.metavar or o.key.upper()) if o.positional else f"--{o.name}"
        one = lambda v: v if v in o.names else _inside(root, v, shown, o.path)  # noqa: E731
        setattr(args, o.key, [one(v) for v in value] if isinstance(value, (list, tuple)) else one(value))
    return args


def setup_from_fields(fields: dict, project: Path | None = None, modes=None):
    """The Setup the model fields name (``modal``'s model options, ``config``, ``set``, ``rig-point``,
    ``damping``), as the command line builds it from the same options."""
    from lumpdyn.workflows.commands import command
    from lumpdyn.workflows.commands.shared import setup_from_args

    return setup_from_args(_parsed(command("modal"), fields, project), modes=modes)


def run_command(command: str, fields: dict, project: Path | None = None):
    """Run API ``command`` (``"modal"``, ``"ema/identify"``; ``"parameters"`` is ``sweep
    --list-parameters``) on ``fields``; returns ``(result, setup or None)``, ``result.to_dict()`` the
    command's ``--json`` document.  A bad command or field: one :class:`InputError` line."""
    from lumpdyn.workflows.commands import command as declared

    name = command.strip("/")
    fields = {k: v for k, v in fields.items() if k not in ("token", "json")}
    if name == "parameters":
        name, fields = "sweep", {**fields, "list-parameters": "true"}
    c = declared(name)
    result = c.run(_parsed(c, fields, project))
    root = Path(project).resolve() if project is not None else None
    if root is not None:
        from lumpdyn.panel.workbench import basket_dir

        result.doc = _relative(result.to_dict(), (f"{basket_dir(root).resolve()}/", f"{root}/"))
    return result, result.setup
