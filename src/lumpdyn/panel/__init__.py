"""The local control panel (issue 20): a Dash page and a JSON API over :mod:`lumpdyn.workflows`.

The panel holds no computation and no file format: it turns form or query fields (the CLI's long
option names) into a :class:`~lumpdyn.workflows.setup.Setup`, calls one run call, stores the run in
the project folder's SQLite file and shows the result's ``to_dict()``.  Dash is imported only by
:mod:`lumpdyn.panel.app`; :mod:`lumpdyn.panel.api` and :mod:`lumpdyn.panel.project` need nothing
but the library.  See docs/panel.md.
"""
