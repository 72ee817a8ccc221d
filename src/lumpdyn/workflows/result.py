"""The base of the run results: a JSON-ready document and the solved objects beside it."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class RunResult:
    """A run's JSON-ready document (``to_dict``), with the solved objects beside it (``extra``,
    not serialised: ``from_dict`` gives the document back without them)."""

    doc: dict
    extra: dict = field(default_factory=dict, compare=False)

    def to_dict(self) -> dict:
        return self.doc

    @classmethod
    def from_dict(cls, d: dict):
        return cls(dict(d))
