"""Issue 21 in Python: the analytic results carry the CLI's flags (the edge-peak
warning; the key sets of ``to_dict()`` are in test_python_face.py), arrays are read-only,
and the network screen takes the CLI's folder lock, refuses mixed versions on Dask
and leaves a Dask run resumable from the same store as the CLI."""

import json
import os
import subprocess
import warnings
from pathlib import Path

import pytest

import corrugation as c
from corrugation import _core, _screen

ROOT = Path(__file__).resolve().parents[3]
BIN = Path(os.environ.get("CORRUGATION_BIN", ROOT / "target" / "release" / "corrugation"))

try:
    from dask.distributed import Client, LocalCluster
except ImportError:  # pragma: no cover - Dask is optional
    HAVE_DASK = False
else:
    HAVE_DASK = True
needs_dask = pytest.mark.skipif(not HAVE_DASK, reason="dask[distributed] not installed")


# 0.2-0.5 m on the case study: the maximum of G sits on the upper end (the CLI
# warns and sets the flag; Gr 4.15e-7 at exactly 0.5 m in the issue).
def test_an_edge_peak_is_flagged_and_warned():
    site = c.Site.case_study()
    with pytest.warns(c.RangeEdgeWarning, match="upper end"):
        g = c.growth_rate(site, 0.2, 0.5)
    assert g.peak_at_range_edge and g.dominant_wavelength_m == 0.5
    with pytest.warns(c.RangeEdgeWarning):
        assert c.control(site, 2.0, min_wavelength_m=0.2, max_wavelength_m=0.5).peak_at_range_edge
    with pytest.warns(c.RangeEdgeWarning):
        assert c.compliance(site, steps=3, min_wavelength_m=0.2, max_wavelength_m=0.5).peak_at_range_edge
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the default range: no warning at all
        assert not c.growth_rate(site).peak_at_range_edge


def test_spectrum_is_read_only():
    import numpy as np

    s = c.growth_spectrum(c.Site.case_study(), np.geomspace(0.02, 0.5, 50))
    assert not s.flags.writeable
    with pytest.raises(ValueError):
        s[0] = 1.0


@pytest.fixture
def small_network(tmp_path):
    if not BIN.is_file():
        pytest.skip(f"CLI binary {BIN} not built")
    subprocess.run([str(BIN), "generate-network", "--sites", "60", "--seed", "2",
                    "--physical-fraction", "0", "--out", str(tmp_path / "net")],
                   check=True, capture_output=True)
    return tmp_path / "net" / "network.csv", tmp_path / "net" / "strategies.toml"


def test_a_folder_in_use_is_refused(small_network, tmp_path):
    net, strategies = small_network
    out = tmp_path / "out"
    held = _core.lock_folder(str(out))
    with pytest.raises(BlockingIOError, match="in use by another screening run"):
        c.screen(net, strategies, out_dir=out)
    held.release()
    assert c.screen(net, strategies, out_dir=out).sites_computed == 60


def test_a_worker_of_another_version_refuses_its_task():
    with pytest.raises(_screen.VersionMismatch, match="same version"):
        _screen.screen_batch_task(b"", None, "0.0.0-other", {})


@needs_dask
def test_a_dask_run_resumes_from_the_clis_store(small_network, tmp_path):
    net, strategies = small_network
    out = tmp_path / "out"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as cluster, Client(cluster) as client:
        r = c.screen(net, strategies, client=client, out_dir=out, batch_size=10)
    assert r.sites_computed == 60 and r.batches == 6
    # The workers kept every site in out/sites: the CLI (paths spelled relative
    # to another folder) recomputes nothing and gives the same table.
    rel = os.path.relpath(net, tmp_path)
    again = subprocess.run([str(BIN), "screen", rel, "--strategies", str(strategies),
                            "--out", str(out), "--json", "--quiet"],
                           check=True, capture_output=True, text=True, cwd=tmp_path)
    v = json.loads(again.stdout)
    assert (v["sites_computed"], v["sites_reused"]) == (0, 60)
    assert (out / "results.csv").read_text() == r.results_csv
