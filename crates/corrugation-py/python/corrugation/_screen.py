"""Network screening (``corrugation screen``) in this process or on a Dask cluster.

In-process, the whole network is screened by the native library with rayon on every
core, without the GIL. With a ``dask.distributed`` ``Client`` the network is split
into batches (the rows without a site file together by physical configuration, so
that its speed nodes are computed once; the rows with a site file in chunks of
``batch_size``), one task a batch. The client reads and validates the network once
(and reads no site file) into a plan it keeps; each task carries its batch's rows
in a compact binary form, so a worker reads only the files those rows name (site
files, speed logs, campaigns), once, and returns its batch's results in the same
form (numbers as their 8 bytes); the plan merges them in network order, without
reading the network again or parsing any text. Results do not depend on the
batching or on the workers: they equal the command line's ``results.csv`` site by
site, bit for bit.
"""

from __future__ import annotations

import csv
import io
import json
import os
import time
import uuid
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Union

from . import _core
from ._results import Note
from ._site import _roughness

PathLike = Union[str, Path]

#: Columns of ``results.csv`` and their Python types (the first seven are the
#: interface contract of the network screen).
RESULT_COLUMNS = (
    "site_id", "strategy", "growth_rate", "dominant_wavelength_m",
    "grind_interval_years", "time_to_limit_years", "model", "rank",
    "grind_interval_factor", "ground_m_per_year", "annual_cost", "note",
)
_FLOAT = {"growth_rate", "dominant_wavelength_m", "grind_interval_years",
          "time_to_limit_years", "ground_m_per_year"}
_OPTIONAL_FLOAT = {"grind_interval_factor", "annual_cost"}


def _row(d: Dict[str, str]) -> Dict[str, Any]:
    """A results.csv row with numbers as numbers: ``inf`` (the limit is never
    reached) as ``math.inf``, an empty field as None. Python's float() of Rust's
    shortest round-trip text is the same double, so no bit is lost."""
    out: Dict[str, Any] = {}
    for k, v in d.items():
        if k in _FLOAT:
            out[k] = float(v)
        elif k in _OPTIONAL_FLOAT:
            out[k] = None if v == "" else float(v)
        elif k == "rank":
            out[k] = int(v)
        else:
            out[k] = v
    return out


def _error(d: Dict[str, str]) -> Dict[str, Any]:
    return {"site_id": d["site_id"], "line": int(d["line"]), "message": d["message"]}


def _frame(rows: List[Dict[str, Any]], columns: Any) -> Any:
    try:
        import pandas as pd  # type: ignore[import-untyped, unused-ignore]
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("as_frame=True / to_frame() needs pandas (pip install pandas)") from e
    return pd.DataFrame(rows, columns=list(columns))


@dataclass(frozen=True, repr=False)
class ScreenResult:
    """The screening of a network.

    ``rows``: one dict per site and strategy, the columns of ``results.csv``
    (``site_id, strategy, growth_rate`` per wheelset pass, ``dominant_wavelength_m``,
    ``grind_interval_years`` and ``time_to_limit_years`` (``math.inf``: Gr <= 0, the
    limit is never reached), ``model`` (analytic | physical), ``rank`` (1 = fastest
    baseline growth), ``grind_interval_factor`` (strategy / baseline),
    ``ground_m_per_year`` (m/year), ``annual_cost`` (None without a price),
    ``note``), sites ranked as in ``results.csv``; a pandas DataFrame with
    ``as_frame=True``. ``errors``: the sites that could not be screened
    (``site_id, line, message``), as ``errors.csv``. ``results_csv`` and
    ``errors_csv`` are those files' text; the counts are those of ``results.json``.
    ``to_dict()`` is ``results.json`` (the object ``screen --json`` prints).
    """

    rows: Any
    errors: Any
    sites_screened: int
    sites_failed: int
    sites_computed: int
    sites_reused: int
    physical_nodes_computed: int
    batches: int
    results_csv: str
    errors_csv: str
    #: results.json as a dict (``screen --json``).
    summary: Dict[str, Any] = field(default_factory=dict)

    def __repr__(self) -> str:
        return (f"ScreenResult(sites_screened={self.sites_screened}, sites_failed={self.sites_failed}, "
                f"sites_computed={self.sites_computed}, sites_reused={self.sites_reused}, "
                f"rows={len(self.rows)}, batches={self.batches})")

    def to_frame(self) -> Any:
        """The rows as a pandas DataFrame (needs pandas)."""
        return self.rows if not isinstance(self.rows, list) else _frame(self.rows, RESULT_COLUMNS)

    def errors_frame(self) -> Any:
        """The errors as a pandas DataFrame (needs pandas)."""
        if not isinstance(self.errors, list):
            return self.errors
        return _frame(self.errors, ("site_id", "line", "message"))

    def to_dict(self) -> Dict[str, Any]:
        """The keys of ``screen --json`` (``results.json``): the counts, ``sites``
        (per site its strategies' results) and ``failures``."""
        return json.loads(json.dumps(self.summary))


class ScreenNote(Note):
    """Something a screening user should know that is not an error (the CLI's
    ``note:`` lines), e.g. a user type replacing a shipped one."""


def _result(text: str, batches: int, as_frame: bool) -> ScreenResult:
    d = json.loads(text)
    for note in d.get("notes", []):
        warnings.warn(note, ScreenNote, stacklevel=3)
    rows = [_row(r) for r in csv.DictReader(io.StringIO(d["results_csv"]))]
    errors = [_error(r) for r in csv.DictReader(io.StringIO(d["errors_csv"]))]
    s = d["summary"]
    r = ScreenResult(
        rows=rows, errors=errors, sites_screened=s["sites_screened"],
        sites_failed=s["sites_failed"], sites_computed=s["sites_computed"],
        sites_reused=s["sites_reused"], physical_nodes_computed=s["physical_nodes_computed"],
        batches=batches, results_csv=d["results_csv"], errors_csv=d["errors_csv"], summary=s,
    )
    if as_frame:
        r = ScreenResult(**{**r.__dict__, "rows": r.to_frame(), "errors": r.errors_frame()})
    return r


def _abs(p: Optional[PathLike]) -> Optional[str]:
    return None if p is None else os.path.abspath(os.fspath(p))


class VersionMismatch(RuntimeError):
    """A Dask worker runs another version of corrugation than the client."""


def screen_batch_task(rows: bytes, strategies: Optional[str], client_version: str,
                      options: Dict[str, Any]) -> bytes:
    """One Dask task: screens the rows it carries (``rows``, the plan's binary form
    of its batch) on the worker that runs it (the native library,
    ``options["threads"]`` rayon threads, without the GIL) and returns the batch's
    report in the same compact form (numbers as their 8 bytes, no text). A worker
    whose corrugation is not the client's version refuses the task (mixed versions
    would give results of two models in one table). Module-level, so that a worker
    imports it from the installed package."""
    if client_version != _core.__version__:
        raise VersionMismatch(
            f"worker runs corrugation {_core.__version__}, the client {client_version}: "
            "install the same version on the client and every worker")
    stop_when = _task_stopped()
    try:
        return _core.screen_batch(rows, strategies, **options, stop_when=stop_when)
    except KeyboardInterrupt:
        if stop_when is None or not stop_when():
            raise
        # Cancelled by the client or its worker closing: Dask drops the outcome.
        raise BatchCancelled("the batch's task was cancelled") from None


class BatchCancelled(RuntimeError):
    """A batch stopped because its Dask task was cancelled or its worker closes."""


def _task_stopped() -> Optional[Callable[[], bool]]:
    """In a Dask task: a check that the task has been cancelled (the client
    released it: Ctrl-C) or that its worker is closing, so that the native batch
    stops within 50 ms instead of running on while the cluster shuts down. None
    outside a task."""
    try:
        from distributed import get_worker
        from distributed.core import Status
        from distributed.worker import thread_state

        worker, key = get_worker(), thread_state.key
    except (ImportError, ValueError, AttributeError):
        return None
    live = (Status.running, Status.paused, Status.closing_gracefully)

    def stopped() -> bool:
        ts = worker.state.tasks.get(key)
        return ts is None or ts.state != "executing" or worker.status not in live

    return stopped


def _follow(futures: List[Any], progress: Optional[Callable[[Dict[str, Any]], Any]]) -> None:
    """Calls ``progress`` as the batches finish (nothing without it)."""
    if progress is None:
        return
    from dask.distributed import as_completed

    progress({"stage": 1, "stages": 1, "name": "screen"})
    for done, _ in enumerate(as_completed(futures), start=1):
        progress({"stage": 1, "done": done, "total": len(futures)})


def _run_tasks(client: Any, plan: Any, strategies: Optional[str], options: Dict[str, Any],
               retries: int, progress: Optional[Callable[[Dict[str, Any]], Any]]) -> List[bytes]:
    """Submits one task a batch of ``plan`` and gathers their reports (bytes). The
    physical configurations come last in the plan and are the long tasks: submitted
    first, so that the analytic chunks fill the gaps. One submission a batch, so
    that no message carries every batch's rows at once. Ctrl-C or a raising
    ``progress``: the tasks are cancelled (their futures released, so that Dask has
    no "exception never retrieved" to print) and the exception goes on."""
    token = uuid.uuid4().hex[:12]
    futures: List[Any] = []
    try:
        for i in reversed(range(len(plan))):
            futures.append(client.submit(
                screen_batch_task, plan.rows(i), strategies=strategies,
                client_version=_core.__version__, options=options,
                key=f"corrugation-screen-{token}-{i}", retries=retries, pure=False))
        _follow(futures, progress)
        return list(client.gather(futures))
    except BaseException:
        client.cancel(futures)
        _wait_stopped(client, f"corrugation-screen-{token}-")
        raise


def _running(prefix: str, dask_worker: Any) -> int:
    """On a worker: its tasks of one run (keys starting with ``prefix``) that still
    hold a thread (executing, or cancelled but not yet returned)."""
    held = ("executing", "long-running", "cancelled", "resumed")
    return sum(1 for k, ts in dask_worker.state.tasks.items()
               if str(k).startswith(prefix) and ts.state in held)


def _wait_stopped(client: Any, prefix: str, seconds: float = 2.0) -> None:
    """After cancelling a run's tasks: waits (at most ``seconds``) until no worker
    runs one (a batch stops within 50 ms of its cancellation, at its next site or
    speed node), so that a cluster closed next finds its workers idle and closes
    without warnings."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        try:
            if not any(client.run(_running, prefix).values()):
                return
        except Exception:  # the cluster is already going: nothing to wait for
            return
        time.sleep(0.02)


def screen(
    network_csv: PathLike,
    strategies: Optional[PathLike] = None,
    client: Any = None,
    *,
    types: Optional[PathLike] = None,
    initial_amplitude_um: Optional[float] = None,
    initial_roughness: Union[None, str, float] = None,
    limit_amplitude_um: float = 100.0,
    grind_cost_per_m: Optional[float] = None,
    node_step_kmh: float = 2.5,
    out_dir: Optional[PathLike] = None,
    batch_size: Optional[int] = None,
    retries: int = 3,
    threads_per_task: int = 1,
    cache_dir: Optional[PathLike] = None,
    as_frame: bool = False,
    data_root: Optional[PathLike] = None,
    wait_for_lock: bool = False,
    progress: Optional[Callable[[Dict[str, Any]], Any]] = None,
) -> ScreenResult:
    """Screens every site of a network file under every strategy, as
    ``corrugation screen NETWORK --strategies F --out DIR`` does.

    ``network_csv``: the network (CSV; columns in docs/screen.md); ``strategies``:
    a strategies TOML (None: the baseline only); ``types``: a folder of track and
    vehicle types (default: ``types/`` beside the network, else the shipped types);
    amplitudes after grinding and at regrinding (um; the start by default each
    site's ``initial_roughness``, row, site file or track type, else
    ``initial_roughness`` here, a spectrum's name or a level in dB, as the CLI's
    ``--initial-roughness``, else 5); ``grind_cost_per_m``: price of
    grinding one metre once (adds ``annual_cost``); ``node_step_kmh``: speed-node
    spacing of the physical model (km/h).

    ``client=None``: in this process, rayon on every core (``RAYON_NUM_THREADS``),
    without the GIL; with ``out_dir`` finished sites and physical nodes are kept
    there and a rerun resumes, as the CLI's ``--out``.

    ``data_root``: every file the network names must lie inside this folder (the
    CLI's ``--data-root``). ``out_dir`` (and ``cache_dir``) are locked for the run:
    another run on them is refused (``BlockingIOError``, an OSError), or waited for with
    ``wait_for_lock=True``.

    ``client``: a ``dask.distributed.Client`` (LocalCluster, dask-jobqueue,
    Kubernetes: the same call). One task per batch (``batch_size`` rows with a
    site file, default about eight tasks per worker thread, or all rows without a
    site file of one physical configuration), each carrying its rows and using ``threads_per_task``
    threads on its worker; a task that raises is retried ``retries`` times, and a
    task whose worker dies is rerun on another (up to the scheduler's
    ``distributed.scheduler.allowed-failures``, default 3). The workers must have
    this package installed and see the network's files at the same absolute paths
    (a shared file system); ``cache_dir`` (shared) keeps physical nodes across
    tasks and runs. With ``out_dir`` (shared) the workers keep finished sites in
    ``out_dir/sites`` (the CLI's store: a rerun after a dead client resumes) and
    the client writes results.csv, errors.csv, results.json and the figures there.
    A worker with another corrugation version refuses its task
    (:class:`VersionMismatch`).

    ``progress(event)`` as in ``case_study``: ``{"stage": 1, "stages": 1, "name":
    "screen"}``, then ``{"stage": 1, "done", "total"}`` (in process: sites and
    physical speed nodes; on Dask: batches); an exception it raises ends the run
    (on Dask the tasks are cancelled) and is raised here. Ctrl-C ends the run
    (``KeyboardInterrupt``): in process at the next site or node; on Dask the
    tasks are cancelled, the running batches stop at their next site or node and
    the call returns once they have (at most 2 s), so that the cluster can close
    without warnings.

    Returns a :class:`ScreenResult`: ``rows`` as list of dicts (or a pandas
    DataFrame with ``as_frame=True``), ``errors``, counts. Raises OSError if the
    network or strategies file cannot be read, ValueError if invalid (a bad site is
    an entry of ``errors``, not an exception).
    """
    network = os.path.abspath(os.fspath(network_csv))
    strategies_path = _abs(strategies)
    types_path = _abs(types)
    out = _abs(out_dir)
    root = _abs(data_root)
    roughness = _roughness(initial_roughness)
    if client is None:
        text = _core.screen_network_local(
            network, strategies_path, types_path, initial_amplitude_um, limit_amplitude_um,
            grind_cost_per_m, node_step_kmh, out, None, root, wait_for_lock, progress,
            roughness)
        return _result(text, 1, as_frame)
    if not (batch_size is None or (isinstance(batch_size, int) and batch_size >= 1)):
        raise ValueError(f"invalid `batch_size`: must be None or an integer >= 1, got {batch_size!r}")
    if not (isinstance(retries, int) and retries >= 0):
        raise ValueError(f"invalid `retries`: must be an integer >= 0, got {retries!r}")
    # One run per folder: the client holds out_dir and cache_dir from the plan to
    # the merged results (the workers write into them under its lock).
    locks = [_core.lock_folder(d, wait_for_lock) for d in (out, _abs(cache_dir)) if d]
    try:
        threads = sum(client.nthreads().values()) or 1
        # Default batches: about eight tasks a worker thread (the scheduler keeps
        # every thread busy, and a slow worker delays the end by a small batch,
        # while the tasks stay long against the scheduler's ~1 ms a task).
        plan = _core.screen_plan(network, types_path, node_step_kmh, batch_size or 0,
                                 8 * threads, root)
        options = dict(
            types=types_path, initial_amplitude_um=initial_amplitude_um,
            initial_roughness=roughness,
            limit_amplitude_um=limit_amplitude_um, grind_cost_per_m=grind_cost_per_m,
            node_step_kmh=node_step_kmh, threads=threads_per_task,
            cache_dir=_abs(cache_dir),
            store_dir=None if out is None else os.path.join(out, "sites"),
            network_csv=network, data_root=root,
        )
        parts = _run_tasks(client, plan, strategies_path, options, retries, progress)
        text = plan.assemble(parts, out)
    finally:
        for lock in locks:
            lock.release()
    return _result(text, len(plan), as_frame)
