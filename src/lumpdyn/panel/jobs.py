"""Long work in the background: a study or a sweep in a job thread, reported through a
:class:`lumpdyn.progress.Progress` and recorded in the project's SQLite file.

One job runs at a time (the machine's cores are the work's).  The job's row (``jobs`` table of
:class:`~lumpdyn.panel.project.Project`) holds its kind, parameters, state, progress and result, so
that a second tab and a restarted server see it; the page polls :meth:`Jobs.view`.  The cancel button
calls :meth:`Jobs.cancel` (``Progress.cancel()``): the library stops at its next safe point and raises
:class:`~lumpdyn.errors.Cancelled`; a sweep then holds only whole Parquet chunks and its manifest.

A job still ``running`` in the file when a server starts was cut off (the server was killed, or
stopped with Ctrl-C): :meth:`Jobs.resume_interrupted` runs it again, a sweep with the sweep's own
``resume`` (only its missing chunks).  Starting a sweep whose folder holds its chunks resumes it too.

The work itself is the workflows' (``run_sweep``, ``run_study``); nothing is computed here.
"""

from __future__ import annotations

import threading
import time
from pathlib import Path

from lumpdyn.errors import Cancelled, InputError, LumpdynError

#: what a job can be, and the folder of the project its products go into
KINDS = ("sweep", "study")
STUDIES = ("springs", "dh", "tyres")
SWEEP_FOLDER = "sweeps"
STUDY_FOLDER = "studies"
#: seconds between two progress writes to the project file (the page polls twice a second)
WRITE_EVERY_S = 0.25
STOPPED = "interrupted: the server stopped; the job resumes when the panel starts on this project again"


def sweep_folder(project, spec: str) -> Path:
    """The results folder of sweep spec ``spec`` (a project file name): ``sweeps/<stem>``."""
    return project.folder / SWEEP_FOLDER / Path(spec).stem


class Jobs:
    """The background jobs of one project (one server)."""

    def __init__(self, project) -> None:
        self.project = project
        self._lock = threading.Lock()
        self._live: dict = {}  # job id -> (thread, Progress)
        self._stopping = False

    # ----------------------------------------------------------------- starting

    def start(self, kind: str, params: dict) -> int:
        """Check ``params`` and start job ``kind``; returns its id.  Bad input, or a job running, is one
        InputError line (nothing started, nothing written)."""
        if kind not in KINDS:
            raise InputError(f"no job kind {kind!r}; kinds are {', '.join(KINDS)}")
        with self._lock:
            running = [j for j, (t, _) in self._live.items() if t.is_alive()]
            if running:
                raise InputError(f"job {running[0]} is still running; cancel it or wait for it")
            work = self._prepare(kind, params)
            job_id = self.project.add_job(kind, params)
            self._launch(job_id, work)
        return job_id

    def _prepare(self, kind: str, params: dict):
        """The checks before any work (they raise), and the work: ``work(progress) -> result dict``."""
        if kind == "sweep":
            from lumpdyn.workflows.studies import check_sweep_folder, prepare_sweep

            spec = self.project.inside(params.get("spec", ""), "sweep spec")
            prepared = prepare_sweep(spec)
            out = sweep_folder(self.project, params["spec"])
            resume = (out / "manifest.json").is_file()
            check_sweep_folder(out, resume)
            return lambda p: self._sweep(prepared, out, resume, p)
        from lumpdyn.workflows.setup import Setup

        name = params.get("study")
        if name not in STUDIES:
            raise InputError(f"study {name!r}: choose from {', '.join(STUDIES)}")
        setup = Setup.from_dict(params.get("setup") or {}, "the page's setup")
        setup.model.vehicle_config()  # a bad configuration is refused before the job
        return lambda p: self._study(setup, name, p)

    def _sweep(self, prepared, out: Path, resume: bool, progress) -> dict:
        import json

        from lumpdyn.workflows.studies import run_sweep

        doc = run_sweep(prepared, out, resume=resume, on_progress=progress.update).to_dict()  # Progress's own update
        sobol = out / "sobol.json"
        doc["folder"] = out.relative_to(self.project.folder).as_posix()
        doc["sobol"] = json.loads(sobol.read_text(encoding="utf-8")) if sobol.is_file() else None
        return doc

    def _study(self, setup, name: str, progress) -> dict:
        from lumpdyn.workflows.files import Outputs
        from lumpdyn.workflows.studies import run_study

        run = run_study(setup, name, step=progress.update)  # Progress's own update: that Progress
        folder = self.project.folder / STUDY_FOLDER / name
        outs = Outputs()
        for fname, content in run.files.items():
            outs.add(folder / fname, content)
        outs.commit()  # all or none, each file atomically; only after the whole study is solved
        doc = run.to_dict()
        doc["folder"] = folder.relative_to(self.project.folder).as_posix()
        doc["figures"] = sorted(f"{doc['folder']}/{f}" for f in run.files if f.endswith(".png"))
        return doc

    def _launch(self, job_id: int, work) -> None:
        from lumpdyn.progress import Progress

        last = [0.0]

        def record(p) -> None:  # the worker's thread: throttled writes, so polling is cheap
            now = time.monotonic()
            if now - last[0] >= WRITE_EVERY_S or p.finished:
                last[0] = now
                self.project.update_job(job_id, done=int(p.done), total=p.total, stage=p.current_stage or "")

        progress = Progress(on_change=record)

        def body() -> None:
            from lumpdyn.threads import blas_threads

            try:
                with blas_threads(1):  # as the command line runs it: one core for the work, one for the page
                    result = work(progress)
            except Cancelled as e:
                if self._stopping:  # Ctrl-C: left running, resumed at the next start
                    self.project.update_job(job_id, done=int(progress.done), message=STOPPED)
                else:
                    self.project.update_job(job_id, state="cancelled", done=int(progress.done),
                                            message=str(e).splitlines()[0] if str(e) else "cancelled")  # fmt: skip
            except LumpdynError as e:
                self.project.update_job(job_id, state="failed", message=str(e).splitlines()[0] if str(e) else
                                        type(e).__name__)  # fmt: skip
            except Exception as e:  # noqa: BLE001 - never a traceback: one line on the page
                line = f"{type(e).__name__}: {e}".splitlines()[0]
                self.project.update_job(job_id, state="failed", message=line)
            else:
                self.project.update_job(job_id, state="done", done=int(progress.done), total=progress.total,
                                        stage="", message="done", result=result)  # fmt: skip
            finally:
                with self._lock:
                    self._live.pop(job_id, None)

        t = threading.Thread(target=body, name=f"lumpdyn-job-{job_id}", daemon=True)
        self._live[job_id] = (t, progress)
        t.start()

    # ----------------------------------------------------------------- the page's side

    def cancel(self, job_id: int | None = None) -> bool:
        """Cancel job ``job_id`` (default: the running one); False where none of this server runs."""
        with self._lock:
            items = list(self._live.items())
        for jid, (t, p) in items:
            if job_id is None or jid == int(job_id):
                p.cancel()
                return True
        return False

    def view(self, job_id: int | None = None) -> dict | None:
        """The job's row (default: the newest), with ``live`` (this server runs it) and the live counts."""
        job = self.project.job(job_id) if job_id is not None else next(iter(self.project.jobs(limit=1)), None)
        if job is None:
            return None
        with self._lock:
            live = self._live.get(job["id"])
        job["live"] = live is not None
        if live is not None:
            snap = live[1].snapshot()
            job.update(done=snap["done"], total=snap["total"], stage=snap["stage"] or job["stage"])
        return job

    def wait(self, job_id: int, timeout: float = 60.0) -> dict:
        """Block until job ``job_id`` is no longer live here (tests, scripts); returns its row."""
        with self._lock:
            live = self._live.get(int(job_id))
        if live is not None:
            live[0].join(timeout)
        return self.view(job_id)

    # ----------------------------------------------------------------- server start and stop

    def resume_interrupted(self) -> list:
        """Run again every job the project file holds as ``running`` (its server was cut off); returns their ids."""
        ids = []
        for job in reversed(self.project.jobs("running")):
            with self._lock:
                if job["id"] in self._live:
                    continue
                try:
                    work = self._prepare(job["kind"], job["params"])
                except LumpdynError as e:
                    self.project.update_job(job["id"], state="failed", message=str(e).splitlines()[0])
                    continue
                self.project.update_job(job["id"], message="resumed after a restart")
                self._launch(job["id"], work)
            ids.append(job["id"])
            break  # one at a time; any other is marked below
        for job in self.project.jobs("running"):
            if job["id"] not in ids:
                self.project.update_job(job["id"], state="failed", message="interrupted; start it again")
        return ids

    def shutdown(self, timeout: float = 20.0) -> None:
        """Stop the running job at its next safe point, left ``running`` so that the next start resumes it."""
        self._stopping = True
        with self._lock:
            items = list(self._live.values())
        for t, p in items:
            p.cancel()
        for t, _ in items:
            t.join(timeout)
