"""The base of the run results: a JSON-ready document and the solved objects beside it."""

from __future__ import annotations

from dataclasses import dataclass, field


class DocResult:
    """What every run result shares: ``to_dict()`` is its JSON-ready ``doc``, and ``from_dict`` gives
    the document back (without the solved objects, which are not serialised)."""

    def to_dict(self) -> dict:
        return self.doc

    @classmethod
    def from_dict(cls, d: dict):
        return cls(dict(d))


@dataclass(frozen=True)
class RunResult(DocResult):
    """A run's JSON-ready document (``to_dict``), with the solved objects beside it (``extra``,
    not serialised: ``from_dict`` gives the document back without them)."""

    doc: dict
    extra: dict = field(default_factory=dict, compare=False)
