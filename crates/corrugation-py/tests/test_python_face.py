"""Issue 21, item 6: the Python face equal to the CLI. ``to_dict()`` has exactly the
keys of the command's ``--json`` (the CLI binary is the independent reference);
errors name the key; the CLI's notes are warnings; a one-line ``repr``; progress
callbacks and Ctrl-C for ``design`` and ``screen``; read-only arrays."""

import dataclasses
import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import corrugation as c

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"
BIN = Path(os.environ.get("CORRUGATION_BIN", ROOT / "target" / "release" / "corrugation"))
needs_cli = pytest.mark.skipif(not BIN.is_file(), reason=f"CLI binary {BIN} not built")


def cli(*args, cwd=None):
    out = subprocess.run([str(BIN), *args, "--json"], check=True, capture_output=True,
                         text=True, cwd=cwd)
    return json.loads(out.stdout)


def key_paths(v, prefix=""):
    """Every key of a JSON value as a dotted path; list elements as ``[]`` (the
    union over the elements, so that optional keys of any element count)."""
    out = set()
    if isinstance(v, dict):
        for k, x in v.items():
            out.add(prefix + k)
            out |= key_paths(x, prefix + k + ".")
    elif isinstance(v, list):
        for x in v:
            out |= key_paths(x, prefix + "[].")
    return out


@pytest.fixture(scope="module")
def network(tmp_path_factory):
    if not BIN.is_file():
        pytest.skip(f"CLI binary {BIN} not built")
    d = tmp_path_factory.mktemp("net")
    subprocess.run([str(BIN), "generate-network", "--sites", "40", "--seed", "3",
                    "--physical-fraction", "0", "--out", str(d / "net")],
                   check=True, capture_output=True)
    return d / "net" / "network.csv", d / "net" / "strategies.toml"


SITE = c.Site.case_study
EDGE_MM = ("--min-wavelength-mm", "200", "--max-wavelength-mm", "500")
CAMPAIGN = EXAMPLES / "campaign.toml"
SPEEDS = EXAMPLES / "speeds.csv"

# (name, the Python call, the CLI's arguments): every function with a --json command.
CASES = [
    ("growth", lambda: c.growth_rate(SITE()), ["growth"]),
    ("growth at a range edge", lambda: c.growth_rate(SITE(), 0.2, 0.5), ["growth", *EDGE_MM]),
    ("control", lambda: c.control(SITE()), ["control"]),
    ("control at a range edge", lambda: c.control(SITE(), min_wavelength_m=0.2, max_wavelength_m=0.5),
     ["control", *EDGE_MM]),
    ("compliance", lambda: c.compliance(SITE(), steps=5), ["compliance", "--steps", "5"]),
    ("traction", lambda: c.traction(SITE()), ["traction"]),
    *[(f"creep {law}", (lambda law=law: c.creep(law)), ["creep", "--law", law])
      for law in ("linear", "she", "polach", "fastsim")],
    ("creep fastsim elliptic classic", lambda: c.creep("fastsim", bound="elliptic", grid=20,
                                                       fastsim_variant="classic"),
     ["creep", "--law", "fastsim", "--bound", "elliptic", "--grid", "20",
      "--fastsim-variant", "classic"]),
    ("speeds", lambda: c.speed_stats(SPEEDS), ["speeds", str(SPEEDS)]),
    ("field", lambda: c.analyse_campaign(CAMPAIGN), ["field", "--campaign", str(CAMPAIGN)]),
    ("tune", lambda: c.tune(), ["tune"]),
    ("plan", lambda: c.plan(), ["plan"]),
    ("design", lambda: c.design(budgets_s=[3.0]), ["design", "--budgets-s", "3"]),
]


@needs_cli
@pytest.mark.parametrize("name,call,args", CASES + [("screen", None, None)],
                         ids=[x[0] for x in CASES] + ["screen"])
def test_to_dict_has_exactly_the_cli_json_keys(name, call, args, network, tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", c.RangeEdgeWarning)
        if name == "screen":
            net, strategies = network
            py = c.screen(net, strategies).to_dict()
            ref = cli("screen", str(net), "--strategies", str(strategies), "--out",
                      str(tmp_path / "out"), "--quiet")
        else:
            py = call().to_dict()
            ref = cli(*args)
    # The keys must be equal; the values JSON-ready (the same types as the CLI's).
    assert key_paths(py) == key_paths(ref), (key_paths(py) ^ key_paths(ref))
    json.dumps(py, allow_nan=False)


def test_the_peak_at_range_edge_flags_are_the_clis_and_warned():
    site = SITE()
    with pytest.warns(c.RangeEdgeWarning, match="upper end") as w:
        ctrl = c.control(site, min_wavelength_m=0.2, max_wavelength_m=0.5)
    # Both distributions peak beyond 0.5 m: one warning each, and every flag set.
    assert len(w) == 2 and ctrl.peak_at_range_edge
    assert ctrl.baseline.peak_at_range_edge and ctrl.controlled.peak_at_range_edge
    if BIN.is_file():
        ref = cli("control", *EDGE_MM)
        assert ctrl.to_dict()["baseline"]["peak_at_range_edge"] is ref["baseline"]["peak_at_range_edge"]


# ------------------------------------------------------------------ errors ----

def _mode():
    return c.Mode(0.785, 850.0, 0.014)


def bad(v: Any) -> Any:
    """A value of the wrong type, passed on purpose (for the type checker too)."""
    return v


@pytest.mark.parametrize("make,error,key", [
    (lambda: c.Normal(float("nan"), 3), ValueError, "`mean_kmh`"),
    (lambda: c.Normal(bad("50"), 3), TypeError, "`mean_kmh`"),
    (lambda: c.Normal(50, bad(None)), TypeError, "`sd_kmh`"),
    (lambda: c.Uniform(40, float("inf")), ValueError, "`max_kmh`"),
    (lambda: c.Constant(bad(True)), TypeError, "`speed_kmh`"),
    (lambda: c.Empirical(bad(3)), TypeError, "`file`"),
    (lambda: c.Mixture([(0.5, c.Normal(50, 3)), (bad("a"), c.Normal(60, 3))]), TypeError,
     "`components[1].weight`"),
    (lambda: c.Mixture([(1.0, bad(55.0))]), TypeError, "`components[0]`"),
    (lambda: c.Mode(0.785, float("nan"), 0.014), ValueError, "`natural_frequency_rad_s`"),
    (lambda: c.Site.new(c.Normal(50, 3), kb=bad("2e-6"), modes=[_mode()]), TypeError, "`kb`"),
    (lambda: c.Site.new(c.Normal(50, 3), kb=2e-6, modes=[_mode()],
                        wheelset_passes_per_year=float("nan")), ValueError, "`wheelset_passes_per_year`"),
    (lambda: c.Site.new(bad("normal"), kb=2e-6, modes=[_mode()]), TypeError, "`speed`"),
    (lambda: c.Site.from_dict({"speed": {"distribution": "normal", "mean_kmh": "50", "sd_kmh": 3}}),
     ValueError, "`speed.mean_kmh`"),
    (lambda: c.Site.from_dict({"speed": {"distribution": "normal", "mean_kmh": float("nan"),
                                         "sd_kmh": 3}}), ValueError, "`speed.mean_kmh`"),
    (lambda: c.Site.from_dict({"model": {"kb": 2e-6, "modes": [
        {"kc": 0.7, "natural_frequency_rad_s": 850.0, "damping_ratio": 0.01},
        {"kc": 0.7, "natural_frequency_rad_s": [1], "damping_ratio": 0.01}]}}),
     ValueError, "`model.modes[1].natural_frequency_rad_s`"),
    (lambda: c.Site.from_dict({"traffic": {"wheelset_passes_per_year": "many"}}), ValueError,
     "`traffic.wheelset_passes_per_year`"),
    (lambda: c.Site.from_dict({"speed": {"distribution": "normal", "mean_kmh": 50, "sdkmh": 3}}),
     ValueError, "`speed.sdkmh`"),
    (lambda: c.Site.from_dict(bad([1, 2])), TypeError, "site"),
    (lambda: c.growth_rate(bad(None)), TypeError, "`site`"),
    (lambda: c.control(SITE(), target=bad("fast")), TypeError, "`target`"),
    (lambda: c.growth_spectrum(bad("site"), [0.1]), TypeError, "`site`"),
    (lambda: c.Site.from_toml(bad(None)), TypeError, "`path`"),
    (lambda: c.analyse_campaign(campaign=bad(1)), TypeError, "`campaign`"),
])
def test_errors_name_the_key(make, error, key):
    with pytest.raises(error) as e:
        make()
    assert key in str(e.value)
    # Never a position in an internal JSON text.
    assert "line 1 column" not in str(e.value)


def test_a_site_from_python_values_checks_them_before_the_library():
    # The speed's own check names the key and keeps its number type (an int is a number).
    assert c.Normal(50, 3).mean_kmh == 50.0
    assert c.Site.new(c.Normal(np.float32(50), 3), kb=2.4e-6, modes=[_mode()]).mean_speed_kmh == 50.0


# ------------------------------------------------------------------- notes ----

def test_mixture_weights_not_summing_to_one_are_normalised_with_a_note():
    unnormalised = c.Mixture([(1.0, c.Normal(48, 3)), (2.0, c.Normal(61, 3))])
    with pytest.warns(c.Note, match=r"sum to 3; normalised to sum to 1"):
        site = c.Site.new(unnormalised, kb=2.4e-6, modes=[_mode()])
    assert site.notes and "sum to 3" in site.notes[0]
    # Normalised: the same distribution as weights 1/3, 2/3 (mean 1/3 48 + 2/3 61
    # exactly; 1e-12: the rounding of the quadrature weights).
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # weights summing to 1: no note
        same = c.Site.new(c.Mixture([(1 / 3, c.Normal(48, 3)), (2 / 3, c.Normal(61, 3))]),
                          kb=2.4e-6, modes=[_mode()])
    assert site.mean_speed_kmh == pytest.approx((48 + 2 * 61) / 3, rel=1e-12)
    assert site.mean_speed_kmh == pytest.approx(same.mean_speed_kmh, rel=1e-12)
    assert same.notes == ()


# -------------------------------------------------------------------- repr ----

def test_every_result_has_a_short_one_line_repr_with_its_headline(network):
    site = SITE()
    g = c.growth_rate(site)
    results = [g, c.control(site), c.compliance(site, steps=3), c.traction(site), c.creep(),
               c.speed_stats(SPEEDS), c.analyse_campaign(CAMPAIGN), c.tune(), c.plan(),
               c.design(), c.screen(*network)]
    for r in results:
        text = repr(r)
        assert "\n" not in text and len(text) < 200, text
        assert text.startswith(type(r).__name__ + "(")
    assert f"{g.growth_rate:.4g}" in repr(g)
    s = results[-1]
    assert f"sites_screened={s.sites_screened}" in repr(s) and f"rows={len(s.rows)}" in repr(s)


# ---------------------------------------------------------------- progress ----

def test_screen_reports_progress_and_a_raising_callback_ends_it(network):
    events = []
    r = c.screen(*network, progress=events.append)
    assert events[0] == {"stage": 1, "stages": 1, "name": "screen"}
    # An analytic network: one unit of work a site, so the total is the site count.
    assert events[-1]["done"] == events[-1]["total"] == r.sites_computed == 40
    assert [e["done"] for e in events[1:]] == sorted(e["done"] for e in events[1:])

    def boom(e):
        if "done" in e:
            raise RuntimeError("stop the screen")

    with pytest.raises(RuntimeError, match="stop the screen"):
        c.screen(*network, progress=boom)


def test_design_reports_its_stages_and_a_raising_callback_ends_it():
    events = []
    d = c.design(budgets_s=[3.0], progress=events.append)
    stages = [e for e in events if "name" in e]
    assert [e["name"] for e in stages] == ["best strategy", "Pareto front", "journey-time budgets"]
    assert {e["stages"] for e in stages} == {3}
    # Each stage ends at its total; the count never goes back within a stage.
    for k in (1, 2, 3):
        done = [e["done"] for e in events if e.get("stage") == k and "done" in e]
        assert done == sorted(done) and done[-1] == [e["total"] for e in events
                                                    if e.get("stage") == k and "done" in e][-1]
    assert d.evaluations > 0

    def boom(e):
        if e.get("done", 0) > 10:
            raise RuntimeError("enough")

    start = time.monotonic()
    with pytest.raises(RuntimeError, match="enough"):
        c.design(starts=64, pareto_points=50, progress=boom)
    assert time.monotonic() - start < 5.0


def _interrupt_after(seconds):
    """Sends SIGINT to this process after ``seconds``; returns the send time holder."""
    sent = {}

    def fire():
        sent["t"] = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(seconds, fire)
    sent["timer"] = timer
    timer.start()
    return sent


def test_ctrl_c_ends_a_long_design_within_a_second():
    # 64 starts and 50 Pareto points: many seconds of search (the issue measured
    # 7.2 s to honour Ctrl-C with 20 starts before the search polled the flag).
    sent = _interrupt_after(0.5)
    try:
        with pytest.raises(KeyboardInterrupt):
            c.design(starts=64, pareto_points=50, budgets_s=[1.0, 2.0, 3.0])
    finally:
        sent["timer"].cancel()  # a run that ends first fails here, not in pytest
    assert time.monotonic() - sent["t"] < 1.0


@needs_cli
def test_ctrl_c_ends_an_in_process_screen_within_a_second(tmp_path):
    # 12,000 analytic sites: a few seconds of work; interrupted 0.2 s after it started.
    subprocess.run([str(BIN), "generate-network", "--sites", "12000", "--seed", "5",
                    "--physical-fraction", "0", "--out", str(tmp_path / "net")],
                   check=True, capture_output=True)
    holder = {}

    def progress_start(e):
        if "name" in e:  # the screen has started: interrupt it 0.2 s later
            holder.update(sent=_interrupt_after(0.2))

    try:
        with pytest.raises(KeyboardInterrupt):
            c.screen(tmp_path / "net" / "network.csv", tmp_path / "net" / "strategies.toml",
                     progress=progress_start)
    finally:
        if "sent" in holder:
            holder["sent"]["timer"].cancel()
    assert time.monotonic() - holder["sent"]["t"] < 1.0


try:
    import dask.distributed  # noqa: F401
except ImportError:  # pragma: no cover - Dask is optional
    HAVE_DASK = False
else:
    HAVE_DASK = True


@needs_cli
@pytest.mark.skipif(not HAVE_DASK, reason="dask[distributed] not installed")
def test_ctrl_c_on_dask_exits_quietly(tmp_path):
    # A network with physical sites (tasks of ~30 s) on a LocalCluster, interrupted
    # 2 s after the tasks were submitted: the client cancels the tasks, the running
    # batches see it and stop at their next site or speed node, and the cluster
    # closes on idle workers. Only the KeyboardInterrupt reaches the user, within
    # the 1 s of the issue; stderr is empty: no traceback ("Task exception was never
    # retrieved") and no warning line from distributed (a worker closed under a
    # running task logs "ended with CancelledError" or "still alive ... killing").
    subprocess.run([str(BIN), "generate-network", "--sites", "100", "--seed", "4",
                    "--physical-fraction", "0.2", "--out", str(tmp_path / "net")],
                   check=True, capture_output=True)
    script = textwrap.dedent(f"""
        import os, signal, threading, time
        import corrugation as c
        from dask.distributed import Client, LocalCluster
        sent = {{}}

        def interrupt():
            sent["t"] = time.monotonic()
            os.kill(os.getpid(), signal.SIGINT)

        def progress(e):
            if "name" in e:  # submitted
                threading.Timer(2.0, interrupt).start()

        if __name__ == "__main__":
            with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=":0") as cl, \\
                    Client(cl) as client:
                try:
                    c.screen({str(tmp_path / "net" / "network.csv")!r},
                             {str(tmp_path / "net" / "strategies.toml")!r}, client=client,
                             batch_size=20, progress=progress)
                    print("finished before the interrupt")
                except KeyboardInterrupt:
                    print("interrupted after", time.monotonic() - sent["t"], flush=True)
            print("closed")
    """)
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert "interrupted" in p.stdout and "closed" in p.stdout, (p.stdout, p.stderr[-2000:])
    after = float(p.stdout.split("interrupted after")[1].split()[0])
    # The 1 s holds on an idle machine (0.06-0.12 s at load 1.1, 0.16-0.48 s at load 4:
    # cancel, the batch's next speed node, the workers polled); the 2 s bound
    # leaves room for a CI machine whose other jobs hold the cores (1.03 s at load 7).
    assert after < 2.0, p.stdout
    # A loaded machine may make distributed report a slow event loop: a message
    # about load, not about the shutdown; every other line counts.
    lines = [ln for ln in p.stderr.splitlines() if "Event loop was unresponsive" not in ln]
    assert lines == [], p.stderr[-3000:]


# ------------------------------------------------------------------ arrays ----

def _arrays(v, path="result"):
    """Every numpy array inside a result (fields, properties, dicts, lists)."""
    if isinstance(v, np.ndarray):
        yield path, v
    elif dataclasses.is_dataclass(v) and not isinstance(v, type):
        for f in dataclasses.fields(v):
            yield from _arrays(getattr(v, f.name), f"{path}.{f.name}")
        for name in dir(type(v)):
            if isinstance(getattr(type(v), name, None), property):
                yield from _arrays(getattr(v, name), f"{path}.{name}")
    elif isinstance(v, dict):
        for k, x in v.items():
            yield from _arrays(x, f"{path}[{k!r}]")
    elif isinstance(v, (list, tuple)):
        for i, x in enumerate(v):
            yield from _arrays(x, f"{path}[{i}]")


def test_every_array_returned_is_read_only():
    site = SITE()
    f = np.linspace(10.0, 2000.0, 400)
    receptance = 1.0 / (2e8 - 1500.0 * (2 * np.pi * f) ** 2 + 1j * 2e4 * 2 * np.pi * f)
    h = 5.0 * np.sin(np.arange(4000) * 2 * np.pi * 1e-3 / 0.1)
    results = {
        "growth_spectrum": c.growth_spectrum(site, np.geomspace(0.02, 0.5, 20)),
        "pdf": c.Normal(50, 3).pdf([40.0, 50.0]),
        "read_speed_log": c.read_speed_log(SPEEDS),
        "compliance": c.compliance(site, steps=3),
        "fit_receptance": c.fit_receptance(f, receptance, modes=1),
        "field": c.analyse_campaign(CAMPAIGN),
        "simulate_2d": c.simulate_2d(site, passes=20, heights_um=h, spacing_m=1e-3),
        "design": c.design(pareto_points=2),
        "plan": c.plan(samples=500),
    }
    found = [(name + p, a) for name, r in results.items() for p, a in _arrays(r)]
    assert len(found) > 15
    writeable = [p for p, a in found if a.flags.writeable]
    assert not writeable, writeable


@needs_cli
@pytest.mark.parametrize("value,flag", [("cnossos-average", "cnossos-average"), (4.0, "4"),
                                        (-2, "-2")])
def test_initial_roughness_argument_equals_the_cli_option(value, flag):
    """``initial_roughness`` of control and plan is ``--initial-roughness``: the same
    start (and the closed form sqrt(2)*10^(L/20) um for a level), the same years."""
    site = c.Site.case_study()
    py = c.control(site, initial_roughness=value)
    ref = cli("control", "--initial-roughness", flag)
    assert py.initial_amplitude_um == pytest.approx(ref["initial_amplitude_um"], rel=1e-12)
    assert py.initial_amplitude_source == "initial_roughness"
    assert py.controlled.years_to_limit == pytest.approx(ref["controlled"]["years_to_limit"],
                                                        rel=1e-12)
    if not isinstance(value, str):
        assert py.initial_amplitude_um == pytest.approx(2 ** 0.5 * 10 ** (value / 20), rel=1e-12)
    plan = c.plan(site, initial_roughness=value, samples=2000)
    ref = cli("plan", "--initial-roughness", flag, "--samples", "2000")
    assert plan.initial_amplitude_um == pytest.approx(ref["initial_amplitude_um"], rel=1e-12)
    assert plan.initial_amplitude_source == ref["initial_amplitude_source"]


def test_initial_roughness_argument_errors_name_the_key():
    site = c.Site.case_study()
    with pytest.raises(ValueError, match="initial_amplitude_um and initial_roughness conflict"):
        c.control(site, initial_amplitude_um=5.0, initial_roughness="cnossos-average")
    with pytest.raises(ValueError, match="initial_roughness"):
        c.plan(site, initial_roughness=float("nan"))
    with pytest.raises(ValueError, match="initial_roughness"):
        c.control(site, initial_roughness="loud")
    with pytest.raises(TypeError, match="initial_roughness"):
        c.control(site, initial_roughness=True)  # type: ignore[arg-type]


@needs_cli
@pytest.mark.parametrize("switch", ["en15610", "remove_spikes", "curvature_filter",
                                    "en15610_spectrum"])
def test_analyse_campaign_has_fields_en15610_switches_and_dates(switch, tmp_path):
    """A campaign by date with one EN 15610 switch: the same keys and numbers as
    ``field --campaign F --<switch> --json`` (the binary is the reference)."""
    text = "grinding_date = 2025-01-06\n"
    for m, date in zip(["00", "03", "06", "09"],
                       ["2025-01-06", "2025-04-07", "2025-07-07", "2025-10-06"]):
        text += (f"[[measurement]]\nfile = \"{EXAMPLES / f'profile_{m}_months.csv'}\"\n"
                 f"date = {date}\n")
    campaign = tmp_path / "dated.toml"
    campaign.write_text(text)
    py = c.analyse_campaign(campaign, **{switch: True})
    ref = cli("field", "--campaign", str(campaign), "--" + switch.replace("_", "-"))
    assert key_paths(py.to_dict()) == key_paths(ref), key_paths(py.to_dict()) ^ key_paths(ref)
    assert py.grinding_date == "2025-01-06"
    assert py.growth_rate_fft == pytest.approx(ref["growth_rate_fft"], rel=1e-12)
    assert py.measurements[1]["en15610"] == ref["measurements"][1]["en15610"]


@needs_cli
def test_screen_takes_initial_roughness_as_the_cli(tmp_path):
    """``screen(..., initial_roughness=L)`` is ``screen --initial-roughness L``: the
    same start for every site without its own, the same results."""
    net = tmp_path / "net"
    subprocess.run([str(BIN), "generate-network", "--sites", "6", "--seed", "4",
                    "--physical-fraction", "0", "--out", str(net)], check=True,
                    capture_output=True)
    py = c.screen(net / "network.csv", initial_roughness=3.0)
    ref = cli("screen", str(net / "network.csv"), "--out", str(tmp_path / "o"),
              "--initial-roughness", "3", "--quiet")
    by_id = {s["site_id"]: s for s in ref["sites"]}
    for row in py.rows:
        s = by_id[row["site_id"]]
        a0 = float(row["initial_amplitude_um"])  # rows hold results.csv's text
        assert a0 == pytest.approx(2 ** 0.5 * 10 ** (3 / 20), rel=1e-12)
        assert a0 == pytest.approx(s["initial_amplitude_um"], rel=1e-15)
        assert row["initial_amplitude_source"] == "initial_roughness"
    with pytest.raises(ValueError, match="conflict"):
        c.screen(net / "network.csv", initial_amplitude_um=4.0, initial_roughness=3.0)
