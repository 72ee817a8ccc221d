"""Model files: JSON and TOML, LUPOS table names as keys."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

from lumpdyn._files import atomic_write_text
from lumpdyn.errors import DataFileError, InputError
from lumpdyn.fe.model import Model


def load_model(path) -> Model:
    """Read a model from ``.json`` or ``.toml`` (YAML is not supported).

    The file holds one object whose keys are LUPOS table names (``Geo``,
    ``Mss``, ``Bcs``, ``RJs``, ``RBE``, ``Rod``, ``Lks``, ``Els``, ``Dmp``,
    ``Loads``), each a list of rows, plus an optional ``name`` and ``rigid_modulus`` [Pa].
    """
    p = Path(path)
    if not p.is_file():
        raise DataFileError(f"{p}: no such model file")
    suffix = p.suffix.lower()
    try:
        if suffix == ".json":
            data = json.loads(p.read_text(encoding="utf-8-sig"))  # a BOM (Windows editors) is no error
        elif suffix == ".toml":
            data = tomllib.loads(p.read_text(encoding="utf-8-sig"))
        else:
            raise DataFileError(f"{p}: unknown model file type {suffix!r} (use .json or .toml)")
    except (json.JSONDecodeError, tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{p}: not a valid {suffix[1:].upper()} file ({exc})") from None
    try:
        return Model.from_dict(data)
    except InputError as exc:
        raise InputError(f"{p}: {exc}") from None


def model_text(model: Model, suffix: str) -> str:
    """The model as JSON or TOML text."""
    data = model.to_dict()
    if suffix == ".json":
        return json.dumps(data, indent=1) + "\n"
    if suffix == ".toml":
        lines = []
        if "name" in data:
            lines.append(f"name = {json.dumps(data.pop('name'), ensure_ascii=False)}")
        for key, rows in data.items():
            if not isinstance(rows, list):  # a scalar setting (rigid_modulus)
                lines.append(f"{key} = {rows!r}")
                continue
            body = ",\n".join("  [" + ", ".join(repr(v) for v in row) + "]" for row in rows)
            lines.append(f"{key} = [\n{body},\n]")
        return "\n".join(lines) + "\n"
    raise DataFileError(f"unknown model file type {suffix!r} (use .json or .toml)")


def save_model(model: Model, path) -> None:
    """Write ``model`` to ``.json`` or ``.toml`` atomically."""
    p = Path(path)
    atomic_write_text(p, model_text(model, p.suffix.lower()))
