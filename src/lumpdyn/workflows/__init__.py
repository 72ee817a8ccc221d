"""The application layer: every workflow a front end runs (the ``lumpdyn`` command, the panel).

- :mod:`~lumpdyn.workflows.setup`: the Setup file (model, solution, options), one TOML dialect.
- one run call per analysis, each returning a result object with ``to_dict()``/``from_dict()``:
  :mod:`~lumpdyn.workflows.model` (modal, damped, parameter list), :mod:`~lumpdyn.workflows.frf`,
  :mod:`~lumpdyn.workflows.solve` (a model file), :mod:`~lumpdyn.workflows.testing` (plan, update,
  correlate), :mod:`~lumpdyn.workflows.ema` (FRF estimation, identification),
  :mod:`~lumpdyn.workflows.studies` (study, sweep), :mod:`~lumpdyn.workflows.springs`,
  :mod:`~lumpdyn.workflows.report`.
- :mod:`~lumpdyn.workflows.files`: path checks, products made in memory through stream writers and
  written all or none (``Outputs``), JSON; :mod:`~lumpdyn.workflows.text`: each result in words.

Nothing is imported here: ``lumpdyn --help`` stays fast.  See ``docs/workflows.md``.
"""
