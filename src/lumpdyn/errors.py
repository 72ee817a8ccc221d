"""One exception family for the whole package.

The CLI turns any :class:`LumpdynError` into one line on stderr and exit code 2.
Anything else escaping to the CLI is a bug.
"""


class LumpdynError(Exception):
    """Base class of every error lumpdyn raises on purpose."""


class InputError(LumpdynError, ValueError):
    """Bad user input: a model table, a data file, an option value."""


class ConstraintError(InputError):
    """Constraints that cannot be resolved (double claims, cycles, unknown nodes)."""


class SolverError(LumpdynError):
    """A numerical problem that has no answer (singular system, mechanism under load)."""


class DataFileError(InputError):
    """A data file (CSV, UFF, JSON, TOML) that cannot be read or is malformed."""


class Cancelled(LumpdynError):
    """A long call stopped at a safe point because its caller cancelled it
    (:meth:`lumpdyn.progress.Progress.cancel`); nothing half-written is left behind."""


class LumpdynWarning(UserWarning):
    """Base class of the warnings lumpdyn gives on purpose (the CLI prints each as one line on stderr)."""


class PhysicalWarning(LumpdynWarning):
    """A value no physical car has: a unit slip (mm read as m, g as kg) or inertias no rigid body has."""
