"""corrugation.screen (issue 16 §4) against the command line's ``screen``.

The reference is the CLI's results.csv for the same generated network: the same
library computes it, so the rows must agree exactly (Rust writes each float in its
shortest round-trip form and Python's float() reads back the same double), in
process and through Dask (LocalCluster, 2 worker processes), also when a worker
is killed while it runs a batch. The networks have analytic and physical sites; the
physical model runs at a 20 km/h node step so that the 3D part costs seconds (the
identity holds for any step).
"""

import csv
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

import corrugation as c

ROOT = Path(__file__).resolve().parents[3]
BIN = Path(os.environ.get("CORRUGATION_BIN", ROOT / "target" / "release" / "corrugation"))
needs_cli = pytest.mark.skipif(not BIN.is_file(), reason=f"CLI binary {BIN} not built")

try:
    import dask  # noqa: F401
    from dask.distributed import Client, LocalCluster, WorkerPlugin
except ImportError:  # pragma: no cover - Dask is optional
    WorkerPlugin = object  # type: ignore[misc, assignment]
    HAVE_DASK = False
else:
    HAVE_DASK = True
needs_dask = pytest.mark.skipif(not HAVE_DASK, reason="dask[distributed] not installed")

NODE_STEP = "20"
# Seed 11, 120 sites, 3 % physical: 118 analytic sites and 2 physical ones on two
# configurations (written by the generator's summary line; checked below).
SITES, SEED, PHYSICAL = "120", "11", "0.03"
BAD_ROW = "BAD1,300,50,100,100000,50,4,no_such_track,appendix_b,\n"


def parse(path_or_text, text=False):
    f = path_or_text if text else Path(path_or_text).read_text()
    return list(csv.DictReader(f.splitlines()))


def typed(rows):
    """CLI rows converted independently of the package: numbers by float()."""
    out = []
    for r in rows:
        d = dict(r)
        for k in ("growth_rate", "dominant_wavelength_m", "grind_interval_years",
                  "time_to_limit_years", "ground_m_per_year"):
            d[k] = float(d[k])
        for k in ("grind_interval_factor", "annual_cost"):
            d[k] = None if d[k] == "" else float(d[k])
        d["rank"] = int(d["rank"])
        out.append(d)
    return out


@pytest.fixture(scope="module")
def network(tmp_path_factory):
    """A generated network with one bad row, and the CLI's screening of it."""
    d = tmp_path_factory.mktemp("screen")
    out = subprocess.run([str(BIN), "generate-network", "--sites", SITES, "--seed", SEED,
                          "--physical-fraction", PHYSICAL, "--out", str(d / "net")],
                         check=True, capture_output=True, text=True)
    assert "2 physical sites" in out.stdout + out.stderr
    net = d / "net" / "network.csv"
    with open(net, "a") as f:
        f.write(BAD_ROW)
    strategies = d / "net" / "strategies.toml"
    subprocess.run([str(BIN), "screen", str(net), "--strategies", str(strategies),
                    "--out", str(d / "cli"), "--node-step-kmh", NODE_STEP, "--quiet",
                    "--allow-failed-sites"],
                   check=True, capture_output=True)
    return net, strategies, d / "cli"


def assert_same_as_cli(r, cli_dir):
    assert r.results_csv == (cli_dir / "results.csv").read_text()
    assert r.errors_csv == (cli_dir / "errors.csv").read_text()
    assert r.rows == typed(parse(cli_dir / "results.csv"))
    assert [e["site_id"] for e in r.errors] == ["BAD1"]
    assert "no_such_track" in r.errors[0]["message"]
    models = {row["model"] for row in r.rows}
    assert models == {"analytic", "physical"}
    # 120 good sites x (baseline + the generator's 3 strategies).
    assert len(r.rows) == 120 * 4 and r.sites_screened == 120 and r.sites_failed == 1


@needs_cli
def test_in_process_screen_equals_cli(network, tmp_path):
    net, strategies, cli_dir = network
    r = c.screen(net, strategies, node_step_kmh=float(NODE_STEP), out_dir=tmp_path / "out")
    assert_same_as_cli(r, cli_dir)
    # The files it writes are the CLI's, and a rerun resumes from them.
    assert (tmp_path / "out" / "results.csv").read_text() == r.results_csv
    again = c.screen(net, strategies, node_step_kmh=float(NODE_STEP), out_dir=tmp_path / "out")
    assert again.sites_reused == 120 and again.sites_computed == 0
    assert again.rows == r.rows


@needs_cli
def test_ctrl_c_stops_an_in_process_screen(network, tmp_path):
    """At a 0.5 km/h node step the two physical sites take several seconds of CPU
    (about 2 s at the default step since the nodes start from one reference state,
    which let the run finish before the signal on a quiet machine); a SIGINT after
    1 s stops the run at its next site or speed node. The timer is cancelled
    whatever happens, so a run that finishes first fails this test, not pytest."""
    import threading
    import time

    net, strategies, _ = network
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            c.screen(net, strategies, out_dir=tmp_path / "out", node_step_kmh=0.5)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 8.0
    # The analytic sites, finished before the stop, are kept for a rerun to reuse
    # (the resume itself: screen::tests::a_stopped_run_is_cancelled_and_resumes).
    assert len(list((tmp_path / "out" / "sites").iterdir())) >= 100


@needs_cli
def test_screen_without_strategies_is_the_baseline(network):
    net, _, cli_dir = network
    r = c.screen(net, node_step_kmh=float(NODE_STEP))
    base = [row for row in typed(parse(cli_dir / "results.csv")) if row["strategy"] == "baseline"]
    # The baseline rows are the same; the factors are all 1 (the baseline's own).
    assert [(x["site_id"], x["growth_rate"]) for x in r.rows] == [
        (x["site_id"], x["growth_rate"]) for x in base]
    assert {x["grind_interval_factor"] for x in r.rows} == {1.0}


def test_screen_errors_are_python_exceptions(tmp_path):
    with pytest.raises(OSError, match="no_such_network.csv"):
        c.screen(tmp_path / "no_such_network.csv")
    net = tmp_path / "n.csv"
    net.write_text("site_id,radius_m\nA,300\n")
    with pytest.raises(ValueError, match="n.csv"):
        c.screen(net)
    net.write_text("site_id,radius_m,cant_mm,length_m,wheelset_passes_per_year,mean_kmh,"
                   "sd_kmh,track_type,vehicle_type,site_file\n")
    with pytest.raises(ValueError, match="limit_amplitude_um"):
        c.screen(net, initial_amplitude_um=100.0, limit_amplitude_um=50.0)


@needs_cli
def test_as_frame_gives_dataframes(network):
    pd = pytest.importorskip("pandas")
    net, strategies, cli_dir = network
    r = c.screen(net, strategies, node_step_kmh=float(NODE_STEP), as_frame=True)
    assert isinstance(r.rows, pd.DataFrame) and isinstance(r.errors, pd.DataFrame)
    assert list(r.rows.columns) == list(c._screen.RESULT_COLUMNS)
    cli = pd.read_csv(cli_dir / "results.csv", keep_default_na=False)
    assert (r.rows["growth_rate"].to_numpy() == cli["growth_rate"].to_numpy()).all()


# ------------------------------------------------------------------- Dask ----

@pytest.fixture(scope="module")
def dask_client():
    if not HAVE_DASK:
        pytest.skip("dask[distributed] not installed")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as cluster, Client(cluster) as client:
        yield client


@needs_cli
@needs_dask
def test_dask_screen_equals_cli(network, dask_client):
    net, strategies, cli_dir = network
    # Small analytic batches: several tasks on each worker.
    r = c.screen(net, strategies, client=dask_client, node_step_kmh=float(NODE_STEP),
                 batch_size=25)
    assert r.batches >= 6
    assert_same_as_cli(r, cli_dir)
    # Every field of every site (results.json: fingerprints, calibration bands,
    # starts, notes, counts) as in process: the batches' binary messages lose nothing.
    local = c.screen(net, strategies, node_step_kmh=float(NODE_STEP))
    assert r.to_dict() == local.to_dict()


class KillFirstScreenTask(WorkerPlugin):
    """Kills its worker process (SIGKILL, as the OOM killer or a lost node does) when
    the first screening task starts executing on any worker; a marker file created
    atomically makes it happen once across the workers and their restarts."""

    def __init__(self, marker):
        self.marker = str(marker)

    def transition(self, key, start, finish, **kwargs):
        if finish != "executing" or "corrugation-screen" not in str(key):
            return
        try:
            fd = os.open(self.marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            return
        os.write(fd, f"{os.getpid()} {key}".encode())
        os.close(fd)
        os.kill(os.getpid(), signal.SIGKILL)


@needs_cli
@needs_dask
def test_dask_screen_survives_a_killed_worker(network, tmp_path):
    import cloudpickle  # type: ignore[import-untyped, unused-ignore]

    # The plugin travels to the workers by value (this test module is not importable there).
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    net, strategies, cli_dir = network
    marker = tmp_path / "killed"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as cluster, Client(cluster) as client:
        pids_before = set(client.run(os.getpid).values())
        client.register_plugin(KillFirstScreenTask(marker))
        r = c.screen(net, strategies, client=client, node_step_kmh=float(NODE_STEP),
                     batch_size=25, retries=2)
        pids_after = set(client.run(os.getpid).values())
    killed_pid = int(marker.read_text().split()[0])
    assert killed_pid in pids_before and killed_pid not in pids_after
    assert_same_as_cli(r, cli_dir)
