"""Network screening (``corrugation screen``) in this process or on a Dask cluster.

In-process, the whole network is screened by the native library with rayon on every
core, without the GIL. With a ``dask.distributed`` ``Client`` the network is split
into batches (the sites of one physical configuration together, so that its speed
nodes are computed once; analytic sites in chunks of ``batch_size``), one task a
batch; each task reads the network on its worker and screens its sites there; the
client gathers the batches' results and merges them in network order. Results do
not depend on the batching or on the workers: they equal the command line's
``results.csv`` site by site, bit for bit.
"""

from __future__ import annotations

import csv
import io
import json
import os
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Union

from . import _core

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
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("as_frame=True / to_frame() needs pandas (pip install pandas)") from e
    return pd.DataFrame(rows, columns=list(columns))


@dataclass(frozen=True)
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

    def to_frame(self) -> Any:
        """The rows as a pandas DataFrame (needs pandas)."""
        return self.rows if not isinstance(self.rows, list) else _frame(self.rows, RESULT_COLUMNS)

    def errors_frame(self) -> Any:
        """The errors as a pandas DataFrame (needs pandas)."""
        if not isinstance(self.errors, list):
            return self.errors
        return _frame(self.errors, ("site_id", "line", "message"))

    def to_dict(self) -> Dict[str, Any]:
        """Rows and errors as lists of dicts, with the counts."""
        return {
            "rows": self.to_frame().to_dict("records") if not isinstance(self.rows, list) else self.rows,
            "errors": self.errors_frame().to_dict("records") if not isinstance(self.errors, list) else self.errors,
            "sites_screened": self.sites_screened,
            "sites_failed": self.sites_failed,
            "sites_computed": self.sites_computed,
            "sites_reused": self.sites_reused,
            "physical_nodes_computed": self.physical_nodes_computed,
            "batches": self.batches,
        }


def _result(text: str, batches: int, as_frame: bool) -> ScreenResult:
    d = json.loads(text)
    rows = [_row(r) for r in csv.DictReader(io.StringIO(d["results_csv"]))]
    errors = [_error(r) for r in csv.DictReader(io.StringIO(d["errors_csv"]))]
    s = d["summary"]
    r = ScreenResult(
        rows=rows, errors=errors, sites_screened=s["sites_screened"],
        sites_failed=s["sites_failed"], sites_computed=s["sites_computed"],
        sites_reused=s["sites_reused"], physical_nodes_computed=s["physical_nodes_computed"],
        batches=batches, results_csv=d["results_csv"], errors_csv=d["errors_csv"],
    )
    if as_frame:
        r = ScreenResult(**{**r.__dict__, "rows": r.to_frame(), "errors": r.errors_frame()})
    return r


def _abs(p: Optional[PathLike]) -> Optional[str]:
    return None if p is None else os.path.abspath(os.fspath(p))


def screen_batch_task(site_ids: List[str], network_csv: str, strategies: Optional[str],
                      options: Dict[str, Any]) -> str:
    """One Dask task: screens ``site_ids`` of the network on the worker that runs it
    (the native library, ``options["threads"]`` rayon threads, without the GIL) and
    returns the batch's results as JSON text. Module-level, so that a worker
    imports it from the installed package."""
    return _core.screen_batch(network_csv, strategies, list(site_ids), **options)


def screen(
    network_csv: PathLike,
    strategies: Optional[PathLike] = None,
    client: Any = None,
    *,
    types: Optional[PathLike] = None,
    initial_amplitude_um: float = 5.0,
    limit_amplitude_um: float = 100.0,
    grind_cost_per_m: Optional[float] = None,
    node_step_kmh: float = 2.5,
    out_dir: Optional[PathLike] = None,
    batch_size: int = 256,
    retries: int = 3,
    threads_per_task: int = 1,
    cache_dir: Optional[PathLike] = None,
    as_frame: bool = False,
) -> ScreenResult:
    """Screens every site of a network file under every strategy, as
    ``corrugation screen NETWORK --strategies F --out DIR`` does.

    ``network_csv``: the network (CSV; columns in docs/screen.md); ``strategies``:
    a strategies TOML (None: the baseline only); ``types``: a folder of track and
    vehicle types (default: ``types/`` beside the network, else the shipped types);
    amplitudes after grinding and at regrinding (um); ``grind_cost_per_m``: price of
    grinding one metre once (adds ``annual_cost``); ``node_step_kmh``: speed-node
    spacing of the physical model (km/h).

    ``client=None``: in this process, rayon on every core (``RAYON_NUM_THREADS``),
    without the GIL; with ``out_dir`` finished sites and physical nodes are kept
    there and a rerun resumes, as the CLI's ``--out``.

    ``client``: a ``dask.distributed.Client`` (LocalCluster, dask-jobqueue,
    Kubernetes: the same call). One task per batch (``batch_size`` analytic sites,
    or all sites of one physical configuration), each using ``threads_per_task``
    threads on its worker; a task that raises is retried ``retries`` times, and a
    task whose worker dies is rerun on another (up to the scheduler's
    ``distributed.scheduler.allowed-failures``, default 3). The workers must have
    this package installed and see the network's files at the same absolute paths
    (a shared file system); ``cache_dir`` (shared) keeps physical nodes across
    tasks and runs. With ``out_dir`` the client writes results.csv, errors.csv,
    results.json and the figures there.

    Returns a :class:`ScreenResult`: ``rows`` as list of dicts (or a pandas
    DataFrame with ``as_frame=True``), ``errors``, counts. Raises OSError if the
    network or strategies file cannot be read, ValueError if invalid (a bad site is
    an entry of ``errors``, not an exception).
    """
    network = _abs(network_csv)
    strategies_path = _abs(strategies)
    types_path = _abs(types)
    out = _abs(out_dir)
    if client is None:
        text = _core.screen_network_local(
            network, strategies_path, types_path, initial_amplitude_um, limit_amplitude_um,
            grind_cost_per_m, node_step_kmh, out, None)
        return _result(text, 1, as_frame)
    if not (isinstance(batch_size, int) and batch_size >= 1):
        raise ValueError(f"invalid `batch_size`: must be an integer >= 1, got {batch_size!r}")
    if not (isinstance(retries, int) and retries >= 0):
        raise ValueError(f"invalid `retries`: must be an integer >= 0, got {retries!r}")
    batches = _core.screen_plan(network, types_path, node_step_kmh, batch_size)
    options = dict(
        types=types_path, initial_amplitude_um=initial_amplitude_um,
        limit_amplitude_um=limit_amplitude_um, grind_cost_per_m=grind_cost_per_m,
        node_step_kmh=node_step_kmh, threads=threads_per_task, cache_dir=_abs(cache_dir),
    )
    # The physical configurations come last in the plan and are the long tasks:
    # submitted first, so that the analytic chunks fill the gaps.
    order = list(reversed(range(len(batches))))
    token = uuid.uuid4().hex[:12]
    futures = client.map(
        screen_batch_task, [batches[i] for i in order],
        network_csv=network, strategies=strategies_path, options=options,
        key=[f"corrugation-screen-{token}-{i}" for i in order],
        retries=retries, pure=False,
    )
    parts = client.gather(futures)
    text = _core.screen_assemble(network, list(parts), out)
    return _result(text, len(batches), as_frame)
