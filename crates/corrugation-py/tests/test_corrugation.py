"""Tests of the Python package against the CLI's JSON (the same library computing
the same numbers: agreement to the last bits is expected, so the tolerance is
1e-12 relative, the round trip of 17-digit JSON) and against closed forms.

The CLI binary is found through $CORRUGATION_BIN or target/release/corrugation;
tests that need it are skipped without it.
"""

import json
import math
import os
import signal
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import corrugation as c

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"
BIN = Path(os.environ.get("CORRUGATION_BIN", ROOT / "target" / "release" / "corrugation"))
# JSON floats are printed with 17 significant digits and parsed back exactly
# (serde_json float_roundtrip), so equal computations agree to rounding.
SAME = dict(rel=1e-12, abs=0.0)

needs_cli = pytest.mark.skipif(not BIN.is_file(), reason=f"CLI binary {BIN} not built")
needs_examples = pytest.mark.skipif(not EXAMPLES.is_dir(), reason="examples/ not found")


def cli(*args):
    out = subprocess.run([str(BIN), *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def table1_site(speed=None):
    """The case-study site built from Python values (Table 1)."""
    return c.Site.new(
        speed=speed or c.Normal(54.7, 4.6),
        kb=2.4e-6,
        modes=[c.Mode(kc=0.785, natural_frequency_rad_s=850.0, damping_ratio=0.014)],
        wheelset_passes_per_year=353_000,
        name="table 1",
    )


# ------------------------------------------------------------------ growth ----

def test_case_study_growth_rate_is_the_documented_value():
    g = c.growth_rate(c.Site.case_study())
    # The README's and issue 14's 8.635e-6 is Gr rounded to 4 digits.
    assert round(g.growth_rate, 9) == pytest.approx(8.635e-6, abs=0)
    assert 0.09 < g.dominant_wavelength_m < 0.12


@needs_cli
def test_growth_rate_equals_cli_json():
    py = c.growth_rate(c.Site.case_study()).to_dict()
    ref = cli("growth")
    for k in ["growth_rate", "dominant_wavelength_m", "dominant_frequency_hz", "mean_speed_kmh",
              "sd_speed_kmh", "annual_rate"]:
        assert py[k] == pytest.approx(ref[k], **SAME), k
    assert py["site"] == ref["site"]


def test_site_from_python_values_equals_the_embedded_site():
    # Same Table 1 numbers → same Gr bits.
    a = c.growth_rate(table1_site()).growth_rate
    b = c.growth_rate(c.Site.case_study()).growth_rate
    assert a == b


def test_constant_speed_spectrum_is_eq25():
    # sigma → 0: G(lambda) = |H(2 pi V/lambda)| - 1 with H of Eq. (25), S = j Omega/omega.
    site = table1_site(c.Constant(54.7))
    v = 54.7 / 3.6
    lam = np.array([0.05, 0.1, 0.11, 0.2])
    s = 1j * (2 * np.pi * v / lam) / 850.0
    h25 = 1.0 + 2.4e-6 * (1.0 - 0.785 / (s * s + 2 * 0.014 * s + 1.0))
    g = c.growth_spectrum(site, lam)
    # The quadrature of a point mass is exact; 1e-9 leaves room for the log/exp round trip.
    np.testing.assert_allclose(g, np.abs(h25) - 1.0, rtol=1e-9)


def test_growth_rate_is_the_maximum_of_the_spectrum():
    site = c.Site.case_study()
    g = c.growth_rate(site)
    lam = np.geomspace(0.05, 0.2, 4001)
    spec = c.growth_spectrum(site, lam)
    assert spec.shape == lam.shape and spec.dtype == np.float64
    # A dense grid cannot exceed the true maximum (1e-9: quadrature rounding), and its
    # best node is within (grid step)^2 x curvature of it: 1e-4 relative is ample.
    assert spec.max() <= g.growth_rate * (1 + 1e-9)
    assert spec.max() >= g.growth_rate * (1 - 1e-4)
    assert abs(lam[spec.argmax()] / g.dominant_wavelength_m - 1) < 1e-3


def test_growth_spectrum_rejects_bad_wavelengths():
    with pytest.raises(ValueError, match="wavelengths_m"):
        c.growth_spectrum(c.Site.case_study(), np.array([0.1, -1.0]))
    with pytest.raises(ValueError, match="one-dimensional"):
        c.growth_spectrum(c.Site.case_study(), np.ones((2, 2)))


def test_speed_distributions():
    n = c.Normal(54.7, 4.6)
    assert n.mean_speed_kmh == pytest.approx(54.7, rel=1e-12)
    assert n.sd_speed_kmh == pytest.approx(4.6, rel=1e-12)
    # The density per km/h integrates to 1 (trapezoid on a fine grid, 1e-6).
    v = np.linspace(20, 90, 20001)
    assert np.trapezoid(n.pdf(v), v) == pytest.approx(1.0, abs=1e-6)
    u = c.Uniform(40, 60)
    assert u.sd_speed_kmh == pytest.approx(20 / math.sqrt(12), rel=1e-12)
    m = c.Mixture([(0.5, c.Normal(48, 3)), (0.5, c.Normal(61, 3.5))])
    # Mixture moments: mean of means; variance = mean variance + variance of means.
    assert m.mean_speed_kmh == pytest.approx(54.5, rel=1e-12)
    var = 0.5 * (9 + 3.5**2) + 0.25 * 13**2
    assert m.sd_speed_kmh == pytest.approx(math.sqrt(var), rel=1e-12)
    s = table1_site().with_speed(m)
    assert s.mean_speed_kmh == pytest.approx(54.5, rel=1e-12)


# ----------------------------------------------------------------- control ----

@needs_cli
def test_control_equals_cli_json_and_closed_form():
    py = c.control(c.Site.case_study()).to_dict()
    ref = cli("control")
    for k in ["grind_interval_factor", "grinding_cost_saving_fraction", "growth_rate_reduction_fraction"]:
        assert py[k] == pytest.approx(ref[k], **SAME), k
    for side in ["baseline", "controlled"]:
        for k, v in ref[side].items():
            assert py[side][k] == pytest.approx(v, **SAME), (side, k)
    # Eq. 1: passes to grow 5 → 100 um = ln 20 / ln(1 + Gr); factor = ratio of passes.
    b, ctl = py["baseline"], py["controlled"]
    assert b["passes_to_limit"] == pytest.approx(math.log(20) / math.log1p(b["growth_rate"]), rel=1e-12)
    assert py["grind_interval_factor"] == pytest.approx(
        math.log1p(b["growth_rate"]) / math.log1p(ctl["growth_rate"]), rel=1e-12)


@needs_cli
def test_compliance_equals_cli_json_and_its_end_points():
    site = c.Site.case_study()
    py = c.compliance(site, steps=5)
    ref = cli("compliance", "--steps", "5")
    np.testing.assert_allclose(py.growth_rate, [p["growth_rate"] for p in ref["points"]], rtol=1e-12)
    # 0 % compliance is the baseline, 100 % the doubled spread.
    assert py.growth_rate[0] == c.growth_rate(site).growth_rate
    assert py.growth_rate[-1] == c.control(site).controlled.growth_rate


@needs_cli
def test_traction_equals_cli_json():
    py = c.traction(c.Site.case_study()).to_dict()
    ref = cli("traction")
    for k in ["uncontrolled_mean_abs_accel_m_s2", "controlled_mean_abs_accel_m_s2", "relative_increase"]:
        assert py[k] == pytest.approx(ref[k], **SAME), k


# ------------------------------------------------------------------ contact ---

def test_linear_creep_is_kalker_closed_form():
    # Kalker linear theory: Fx = -G ab C11 xi, Fy = -G ab C22 eta - G (ab)^1.5 C23 phi.
    kw = dict(xi=1e-4, eta=-2e-4, phi_per_m=0.1, normal_force_n=82e3, a_m=8e-3, b_m=4e-3)
    f = c.creep("linear", **kw)
    k = f.kalker
    g, ab = 82e9, 8e-3 * 4e-3
    assert f.fx_n == pytest.approx(-g * ab * k["c11"] * 1e-4, rel=1e-12)
    assert f.fy_n == pytest.approx(-g * ab * k["c22"] * -2e-4 - g * ab**1.5 * k["c23"] * 0.1, rel=1e-12)


@needs_cli
def test_creep_equals_cli_json():
    for law in ["linear", "she", "fastsim"]:
        py = c.creep(law).to_dict()
        ref = cli("creep", "--law", law)
        for k in ["fx_n", "fy_n", "mz_nm", "frictional_power_w"]:
            assert py[k] == pytest.approx(ref[k], **SAME), (law, k)


def test_creep_errors_name_the_key():
    with pytest.raises(ValueError, match="normal_force_n"):
        c.creep(normal_force_n=-1.0)
    with pytest.raises(ValueError, match="law"):
        c.creep("magic")


# ------------------------------------------------------- speeds, receptance ---

def test_speed_stats_match_numpy():
    rng = np.random.default_rng(7)
    v = rng.normal(54.7, 4.6, 2000)
    s = c.speed_stats(v)
    assert s.n == 2000
    assert s.mean_kmh == pytest.approx(v.mean(), rel=1e-12)
    assert s.sd_kmh == pytest.approx(v.std(ddof=1), rel=1e-12)
    assert s.min_kmh == v.min() and s.max_kmh == v.max()


@needs_cli
@needs_examples
def test_speed_stats_of_the_example_log_equals_cli_json():
    py = c.speed_stats(EXAMPLES / "speeds.csv").to_dict()
    ref = subprocess.run([str(BIN), "speeds", str(EXAMPLES / "speeds.csv"), "--json"],
                         check=True, capture_output=True, text=True)
    ref = json.loads(ref.stdout)
    for k in ["n", "mean_kmh", "sd_kmh", "kde_bandwidth_kmh"]:
        assert py[k] == pytest.approx(ref[k], **SAME), k


def test_fit_receptance_recovers_a_single_mode():
    # R = 1/(k - m w^2 + j c w): f_n = sqrt(k/m)/2pi, zeta = c / (2 sqrt(k m)).
    m, k, cc = 100.0, 4e8, 4e4
    f = np.geomspace(50, 1000, 200)
    w = 2 * np.pi * f
    r = 1.0 / (k - m * w**2 + 1j * cc * w)
    fit = c.fit_receptance(f, r, modes=1)
    # Noise-free data of the model itself: the fit is exact to LM's tolerance.
    assert fit.natural_frequency_hz[0] == pytest.approx(math.sqrt(k / m) / (2 * math.pi), rel=1e-6)
    assert fit.damping_ratio[0] == pytest.approx(cc / (2 * math.sqrt(k * m)), rel=1e-5)
    assert fit.rms_relative_residual < 1e-6


def test_fit_receptance_rejects_mismatched_arrays():
    with pytest.raises(ValueError):
        c.fit_receptance(np.array([1.0, 2.0]), np.array([1j]))


# ------------------------------------------------------------ field, tuning ---

@needs_cli
@needs_examples
def test_analyse_campaign_equals_cli_json():
    campaign = EXAMPLES / "campaign.toml"
    py = c.analyse_campaign(campaign).to_dict()
    ref = cli("field", "--campaign", str(campaign))
    for k in ["growth_rate_fft", "growth_rate_third_octave", "dominant_wavelength_m", "annual_rate_fft"]:
        assert py[k] == pytest.approx(ref[k], **SAME), k
    assert len(py["measurements"]) == len(ref["measurements"])


def test_embedded_campaign_equals_the_example_files():
    if not EXAMPLES.is_dir():
        pytest.skip("examples/ not found")
    a = c.analyse_campaign()
    b = c.analyse_campaign(EXAMPLES / "campaign.toml")
    assert a.growth_rate_fft == b.growth_rate_fft
    np.testing.assert_array_equal(a.wheelset_passes, b.wheelset_passes)


@needs_cli
def test_tune_equals_cli_json():
    t = c.tune()
    py = t.to_dict()
    ref = cli("tune")
    for k in ["kb", "growth_rate", "dominant_wavelength_m"]:
        assert py[k] == pytest.approx(ref[k], **SAME), k
    tuned = t.tuned_site()
    # The tuned site reproduces the tuned Gr: its parameters are written to 5
    # significant digits (relative rounding <= 5e-6 each); Gr near a resonance of
    # width zeta ~ 0.014 amplifies an error in omega by ~1/zeta, so 5e-4 (the CLI's
    # tune test uses the same bound).
    assert c.growth_rate(tuned).growth_rate == pytest.approx(py["growth_rate"], rel=5e-4)


# ------------------------------------------------------------- simulations ----

def test_simulate_2d_periodic_grows_at_the_analytic_rate_at_constant_speed():
    # At constant speed each pass multiplies every Fourier component of a periodic
    # profile by |H|: the fitted rate equals G(lambda) at the dominant wavelength
    # (Eq. 23 at sigma = 0) to rounding of the exponential fit.
    site = table1_site(c.Constant(54.7))
    dx, n = 1e-3, 4000
    x = np.arange(n) * dx
    h = 5.0 * np.sin(2 * np.pi * x / 0.1)  # um, 40 periods of 100 mm
    r = c.simulate_2d(site, passes=20000, heights_um=h, spacing_m=dx, accel=100, method="periodic")
    g = c.growth_spectrum(site, np.array([r.dominant_wavelength_m]))[0]
    assert r.dominant_wavelength_m == pytest.approx(0.1, rel=1e-9)
    assert r.peak_growth_rate == pytest.approx(g, rel=1e-3)
    assert r.history_peak_um.shape == r.history_wheelset_passes.shape
    assert r.final_profile_height_um.shape == (n,)


@needs_cli
@needs_examples
def test_simulate_2d_equals_cli(tmp_path):
    prof = EXAMPLES / "profile_00_months.csv"
    args = ["--profile", str(prof), "--passes", "2000", "--accel", "10", "--seed", "3", "--detrend"]
    subprocess.run([str(BIN), "simulate-2d", *args, "--out", str(tmp_path), "--quiet"],
                   check=True, capture_output=True)
    ref = json.loads((tmp_path / "summary.json").read_text())
    py = c.simulate_2d(c.Site.case_study(), 2000, profile=prof, accel=10, seed=3, detrend=True,
                       snapshot_every=ref.get("snapshot_every"))
    for k in ["peak_growth_rate", "dominant_wavelength_m", "final_peak_um", "initial_peak_um"]:
        assert py.to_dict()[k] == pytest.approx(ref[k], **SAME), k


def test_simulate_3d_small_amplitude_decoupled_reduces_to_2d():
    # Friction 0.002 and no conicity (full sliding, no contact damping): the 3D
    # transfer reduces to the frozen-creepage limit of Eq. 18 (the CLI's 'decoupled'
    # check); their spectra have the same shape.
    r = c.simulate_3d_small_amplitude()
    d = r.decoupled
    corr = np.corrcoef(d.growth_3d, d.growth_2d_frozen)[0, 1]
    assert corr > 0.99
    assert r.full.wavelengths_m.shape == r.full.growth_3d.shape
    # At the site contact the constant-force Eq. 19 follows the 3D shape (issue 13,
    # as the CLI's small_amplitude_json test).
    assert np.corrcoef(r.full.growth_3d, r.full.growth_2d)[0, 1] >= 0.8


def test_simulate_3d_small_run_is_seeded():
    a = c.simulate_3d(sets=1, passes=2, accel=50, seed=4)
    b = c.simulate_3d(sets=1, passes=2, accel=50, seed=4)
    assert a.growth_rate == b.growth_rate  # same seed → same bits
    assert a.wavelengths_m.shape == a.mean_growth_spectrum.shape
    # The default initial profile is the CLI's: the embedded 3-month example.
    assert "profile_03_months.csv (embedded)" in a.profile


def same_json(py, ref, path=""):
    """Every key of the CLI's JSON `ref` is in `py` with the same value (floats to
    JSON round-trip precision, SAME)."""
    if isinstance(ref, dict):
        for k, v in ref.items():
            assert k in py, f"{path}.{k} missing"
            same_json(py[k], v, f"{path}.{k}")
    elif isinstance(ref, list):
        assert len(py) == len(ref), path
        for i, (a, b) in enumerate(zip(py, ref)):
            same_json(a, b, f"{path}[{i}]")
    elif isinstance(ref, float):
        assert py == pytest.approx(ref, **SAME), path
    else:
        assert py == ref, path


@needs_cli
def test_simulate_3d_equals_cli_json():
    # Two sets of two bogie passes on the default (embedded example) profile: a few
    # seconds. The same library run from the same request: the same bits.
    args = ["--sets", "2", "--passes", "2", "--accel", "50", "--seed", "4", "--estimator", "smoothed"]
    ref = cli("simulate-3d", *args)
    py = c.simulate_3d(sets=2, passes=2, accel=50, seed=4, estimator="smoothed").to_dict()
    ref.pop("run_time_s")  # wall time of the passes, not a result
    same_json(py, ref)
    # The Python extras: Fig. 11's curve starts at 1 (amplitude / its start) after
    # 0 wheelset passes and has one point per bogie pass plus the start.
    assert py["growth_curve_mean"][0] == 1.0 and py["growth_curve_wheelset_passes"][0] == 0.0
    assert len(py["growth_curve_mean"]) == 3 and len(py["set_speeds_kmh"]) == 2


@pytest.mark.parametrize("kwargs, flag", [
    (dict(sets=0), "--sets"),
    (dict(passes=1), "--passes"),
    (dict(accel=0.0), "--accel"),
    (dict(dt_s=1e-3), "--dt-s"),
    (dict(wear_calibration=float("nan")), "--wear-calibration"),
    (dict(sd_scale=-1.0), "--sd-scale"),
    (dict(estimator="bogus"), "estimator"),
    (dict(profile="/nonexistent/p.csv"), "cannot read profile /nonexistent/p.csv"),
])
def test_simulate_3d_invalid_option_is_valueerror_naming_it(kwargs, flag):
    # Refused by the library's request before any pass runs.
    with pytest.raises(ValueError, match=flag):
        c.simulate_3d(**kwargs)


def test_simulate_3d_small_amplitude_invalid_option_is_valueerror():
    with pytest.raises(ValueError, match="--dt-s"):
        c.simulate_3d_small_amplitude(dt_s=0.0)
    with pytest.raises(ValueError, match="--wear-calibration"):
        c.simulate_3d_small_amplitude(wear_calibration=-1.0)


def test_ctrl_c_interrupts_a_3d_run():
    # The defaults are the paper's run (a minute or more); Ctrl-C sets the library's
    # cancel flag, checked after every bogie pass (about a second each).
    t = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    t.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            c.simulate_3d()
    finally:
        t.cancel()  # a run that ends first fails here, not in pytest
    assert time.monotonic() - start < 15.0


# ----------------------------------------------- errors, GIL and interrupts ---

def test_missing_site_file_is_oserror(tmp_path):
    with pytest.raises(OSError, match="nope.toml"):
        c.Site.from_toml(tmp_path / "nope.toml")


def test_invalid_site_is_valueerror_naming_the_key(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text('[speed]\ndistribution = "normal"\nmean_kmh = 50\nsd_kmh = -1\n')
    with pytest.raises(ValueError, match="sd_kmh"):
        c.Site.from_toml(p)
    with pytest.raises(ValueError, match="missing \\[model\\]"):
        c.growth_rate(c.Site.from_toml_str('[speed]\ndistribution = "constant"\nspeed_kmh = 50\n'))


def test_results_are_frozen_and_serialisable():
    g = c.growth_rate(c.Site.case_study())
    with pytest.raises(Exception):
        g.growth_rate = 0.0
    json.dumps(c.compliance(c.Site.case_study(), steps=3).to_dict())


def long_2d():
    site = c.Site.case_study()
    h = np.sin(np.arange(20000) * 2 * np.pi * 1e-3 / 0.1)
    return lambda: c.simulate_2d(site, passes=10**9, heights_um=h, spacing_m=1e-3, accel=1)


def test_ctrl_c_interrupts_a_long_run():
    run = long_2d()
    t = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    t.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            run()
    finally:
        t.cancel()  # a run that ends first fails here, not in pytest
    # The waiting thread polls every 50 ms and the run stops after its current pass.
    assert time.monotonic() - start < 5.0


def test_long_runs_release_the_gil():
    run = long_2d()
    counter = {"n": 0}
    done = threading.Event()

    def spin():
        while not done.is_set():
            counter["n"] += 1

    th = threading.Thread(target=spin)
    th.start()
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            run()
    finally:
        timer.cancel()
        done.set()
        th.join()
    # A thread that held the GIL for the whole second would leave the counter near 0.
    assert counter["n"] > 10_000


def test_case_study_reports_stages_and_stops_on_a_raising_callback():
    events = []

    def progress(e):
        events.append(e)
        if len(events) >= 2:
            raise RuntimeError("stop")

    start = time.monotonic()
    # The callback's exception ends the run and is the call's exception.
    with pytest.raises(RuntimeError, match="stop"):
        c.case_study(progress=progress)
    assert events[0]["stage"] == 1 and events[0]["stages"] == 5 and "field" in events[0]["name"]
    # Stopped at the next check, long before the few minutes of a full run.
    assert time.monotonic() - start < 60
