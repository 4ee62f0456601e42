"""corrugation: wear-type rail corrugation growth and speed-distribution control.

Python bindings of the Rust toolkit ``corrugation``, which implements and checks
itself against the case study "A case study of wear-type rail corrugation
prediction and control using speed variation" (Bellette, Meehan, Daniel et al.):
the analytic expected-growth model (Eq. 2, 3, 23), the 2D and 3D time-domain
models, the field pipeline, the control study, the speed-strategy design, the
grinding plan and the network screen. SI units inside; every name at the boundary
carries its unit (``speed_kmh``, ``height_um``, ``wavelength_m``).

A site: ``Site.case_study()``, ``Site.from_toml(path)`` (the site file of
docs/site-file.md), ``Site.from_dict({...})`` or ``Site.new(speed=Normal(54.7,
4.6), kb=..., modes=[Mode(...)])``. Functions (each as the CLI command of the same
name, same arguments and numbers): ``growth_rate``, ``growth_spectrum``,
``control``, ``compliance``, ``traction``, ``creep``, ``speed_stats``,
``read_speed_log``, ``fit_receptance``, ``analyse_campaign`` (``field``),
``tune``, ``simulate_2d``, ``simulate_3d``, ``simulate_3d_small_amplitude``,
``case_study``, ``design``, ``plan``, ``screen``.

Results are frozen dataclasses with a one-line ``repr``; arrays are read-only
``numpy.ndarray``s; ``to_dict()`` gives exactly the keys of the command's ``--json``
output. ``growth_rate``, ``control`` and ``compliance`` carry the CLI's
``peak_at_range_edge`` and warn (:class:`RangeEdgeWarning`) as the CLI does; the
CLI's notes are :class:`Note` warnings. Errors: ``TypeError`` (an argument of the
wrong type, naming it), ``ValueError`` (a bad value or file content, the library's
message naming the key, file or line) or ``OSError`` (a file that cannot be read
or written). Long computations release the GIL and stop on Ctrl-C
(``KeyboardInterrupt``); ``case_study``, ``design`` and ``screen`` take a
``progress`` callable (called with a dict; an exception it raises ends the run).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Callable, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._results import (
    CaseStudy, CaseStudyRow, CompliancePoints, ControlStudy, CreepForces, Design, DesignEvaluation,
    FieldAnalysis, Figure, GrindingPlan, GrowthRate, MonteCarlo3D, Note, RangeEdgeWarning,
    ReceptanceFit, ScenarioGrowth, Series, Simulation2D, SmallAmplitude3D, SmallAmplitudeCase,
    SpeedStats, StrategyPlan, Traction, Tuning, _array, _build, _readonly, _warn_range_edge,
)
from ._screen import ScreenNote, ScreenResult, screen
from ._site import _roughness
from ._site import (
    Constant, Empirical, Mixture, Mode, Normal, Site, Uniform, _inner, _path_arg, _site,
)

__version__ = _core.__version__

PathLike = Union[str, Path]
#: A ``progress`` callable: called with one dict per event.
Progress = Callable[[Dict[str, Any]], Any]

__all__ = [
    "Site", "Normal", "Uniform", "Constant", "Mixture", "Empirical", "Mode",
    "GrowthRate", "ControlStudy", "ScenarioGrowth", "CompliancePoints", "Traction",
    "CreepForces", "SpeedStats", "ReceptanceFit", "FieldAnalysis", "Tuning",
    "Simulation2D", "MonteCarlo3D", "SmallAmplitude3D", "SmallAmplitudeCase", "CaseStudy",
    "CaseStudyRow", "Figure", "Series", "growth_rate", "growth_spectrum", "control",
    "compliance", "traction", "creep", "speed_stats", "read_speed_log", "fit_receptance",
    "analyse_campaign", "tune", "simulate_2d", "simulate_3d", "simulate_3d_small_amplitude",
    "case_study", "screen", "ScreenResult", "ScreenNote", "design", "Design",
    "DesignEvaluation", "plan", "GrindingPlan", "StrategyPlan", "RangeEdgeWarning", "Note",
]


# --------------------------------------------------------------- functions ----

def growth_rate(site: Site, min_wavelength_m: float = 0.01, max_wavelength_m: float = 1.0) -> GrowthRate:
    """Gr = max G(lambda) over [min, max] wavelength (m) (Eq. 3 with Eq. 23)."""
    d = json.loads(_core.growth_rate(_site(site), min_wavelength_m, max_wavelength_m))
    _warn_range_edge(d)
    return _build(GrowthRate, d)


def growth_spectrum(site: Site, wavelengths_m: Any) -> np.ndarray:
    """G(lambda) per wheelset pass (Eq. 23) at each wavelength (m): a float64 array
    of the shape of ``wavelengths_m`` (1-D)."""
    w = np.ascontiguousarray(wavelengths_m, dtype=np.float64)
    if w.ndim != 1:
        raise ValueError(f"invalid `wavelengths_m`: must be one-dimensional, got shape {w.shape}")
    return _readonly(_core.growth_spectrum(_site(site), w))


def control(
    site: Site,
    sd_scale: float = 2.0,
    target: Optional[Site] = None,
    compliance: float = 1.0,
    initial_amplitude_um: Optional[float] = None,
    limit_amplitude_um: float = 100.0,
    min_wavelength_m: float = 0.01,
    max_wavelength_m: float = 1.0,
    initial_roughness: Union[None, str, float] = None,
) -> ControlStudy:
    """Growth under a controlled distribution (Section 5): the site's spread scaled
    by ``sd_scale`` about its mean, or ``target``'s distribution; a fraction
    ``compliance`` of drivers follows it (Section 6.2). The start after grinding:
    ``initial_amplitude_um``, else ``initial_roughness`` (a standard spectrum's name
    such as ``"cnossos-average"``, or a level in dB re 1 um) at the baseline's
    dominant wavelength, else the site's ``initial_roughness``, else 5 um."""
    d = json.loads(_core.control(_site(site), sd_scale, _inner(target, "target"), compliance,
                                 initial_amplitude_um, limit_amplitude_um,
                                 min_wavelength_m, max_wavelength_m,
                                 _roughness(initial_roughness)))
    _warn_range_edge(d)
    d["baseline"] = _build(ScenarioGrowth, d["baseline"])
    d["controlled"] = _build(ScenarioGrowth, d["controlled"])
    return _build(ControlStudy, d)


def compliance(
    site: Site,
    sd_scale: float = 2.0,
    target: Optional[Site] = None,
    steps: int = 11,
    min_wavelength_m: float = 0.01,
    max_wavelength_m: float = 1.0,
) -> CompliancePoints:
    """Gr against driver compliance at ``steps`` values from 0 to 1 (Fig. 15)."""
    d = json.loads(_core.compliance(_site(site), sd_scale, _inner(target, "target"), steps,
                                    min_wavelength_m, max_wavelength_m))
    _warn_range_edge(d)
    pts = d["points"]
    return CompliancePoints(
        site=d["site"],
        compliance=_array([p["compliance"] for p in pts]),
        growth_rate=_array([p["growth_rate"] for p in pts]),
        dominant_wavelength_m=_array([p["dominant_wavelength_m"] for p in pts]),
        peak_at_range_edge_points=_array([p["peak_at_range_edge"] for p in pts], dtype=bool),
        peak_at_range_edge=bool(d["peak_at_range_edge"]),
    )


def traction(
    site: Site,
    sd_scale: float = 2.0,
    target: Optional[Site] = None,
    approach_distance_m: float = 70.0,
    stopping_fraction: float = 0.5,
    stopping_speed_kmh: float = 0.0,
    express_speed_kmh: float = 60.0,
    station_sd_kmh: Optional[float] = None,
) -> Traction:
    """Mean |acceleration| between station and site over ``approach_distance_m``
    before and after the change (Section 6.1, Eq. 4, 5)."""
    return _build(Traction, json.loads(_core.traction(
        _site(site), sd_scale, _inner(target, "target"), approach_distance_m, stopping_fraction,
        stopping_speed_kmh, express_speed_kmh, station_sd_kmh)))


def creep(
    law: str = "fastsim",
    xi: float = 0.0,
    eta: float = -6.25e-4,
    phi_per_m: float = 0.625,
    normal_force_n: float = 82e3,
    a_m: float = 8e-3,
    b_m: float = 4e-3,
    mu: float = 0.3,
    shear_modulus_pa: float = 82e9,
    poisson_ratio: float = 0.28,
    speed_m_s: float = 15.0,
    grid: int = 40,
    bound: str = "parabolic",
    polach_set: str = "dry",
    fastsim_variant: str = "corrected",
) -> CreepForces:
    """Creep forces of one contact, as ``creep``: ``law`` = linear | she | polach |
    fastsim; creepages xi, eta (-) and spin phi (1/m); normal force (N); semi-axes a
    (rolling direction) and b (m); friction; material; rolling speed (m/s); FASTSIM's
    ``grid`` (N x N), traction ``bound`` (parabolic | elliptic) and
    ``fastsim_variant`` (corrected: CONTACT's large-creepage correction | classic);
    Polach's ``polach_set`` (dry | wet | kalker)."""
    return _build(CreepForces, json.loads(_core.creep(
        law, xi, eta, phi_per_m, normal_force_n, a_m, b_m, mu, shear_modulus_pa,
        poisson_ratio, speed_m_s, grid, bound, polach_set, fastsim_variant)))


def speed_stats(speeds_kmh: Union[Any, PathLike], site: Optional[Site] = None) -> SpeedStats:
    """Statistics of a speed log, as ``speeds``: an array of speeds (km/h, one per
    bogie pass) or a CSV file with a ``speed_kmh`` column (then ``file`` names it);
    with ``site``, the site's distribution beside the log (Section 3, Fig. 6)."""
    file = None
    if isinstance(speeds_kmh, (str, Path)):
        file = str(speeds_kmh)
        speeds_kmh = read_speed_log(speeds_kmh)
    v = np.ascontiguousarray(speeds_kmh, dtype=float)
    return _build(SpeedStats, json.loads(_core.speed_stats(v, file, _inner(site))))


def read_speed_log(path: PathLike) -> np.ndarray:
    """The speeds (km/h) of a speed-log CSV with a ``speed_kmh`` column (read-only)."""
    return _readonly(_core.read_speed_log(_path_arg("path", path)))


def fit_receptance(freq_hz: Any, receptance: Any, modes: int = 5) -> ReceptanceFit:
    """Modal fit of a receptance (m/N, complex) at ``freq_hz`` (Hz) with ``modes``
    single-degree-of-freedom terms (Section 4.2, Figs. 8, 9)."""
    f = np.ascontiguousarray(freq_hz, dtype=np.float64)
    r = np.ascontiguousarray(receptance, dtype=np.complex128)
    if f.ndim != 1 or r.shape != f.shape:
        raise ValueError(f"invalid receptance: freq_hz {f.shape} and receptance {r.shape} must be 1-D of one length")
    return _build(ReceptanceFit, json.loads(_core.fit_receptance(f, r, modes)))


def analyse_campaign(
    campaign: Optional[PathLike] = None,
    site: Optional[Site] = None,
    limit_um: float = 100.0,
    band_pass_short_mm: float = 30.0,
    band_pass_long_mm: float = 300.0,
    en15610: bool = False,
    remove_spikes: bool = False,
    curvature_filter: bool = False,
    en15610_spectrum: bool = False,
) -> FieldAnalysis:
    """Field campaign analysis (Section 3, Eq. 1): ``campaign`` TOML file (None: the
    embedded synthetic example campaign; profiles or dates as ``field`` reads them);
    the site gives the traffic. EN 15610 as ``field``'s switches: ``en15610`` (spike
    removal and curvature processing, with the standard's spectrum), or
    ``remove_spikes``, ``curvature_filter``, ``en15610_spectrum`` alone; each
    measurement's ``en15610`` entry reports what changed."""
    return _build(FieldAnalysis, json.loads(_core.analyse_campaign(
        _path(campaign, "campaign"), _inner(site), limit_um,
        band_pass_short_mm, band_pass_long_mm, en15610, remove_spikes,
        curvature_filter, en15610_spectrum)))


def tune(
    site: Optional[Site] = None,
    campaign: Optional[PathLike] = None,
    damping_ratio: Optional[float] = None,
    damping_ratio_rel_sd: float = 0.1,
) -> Tuning:
    """Tunes Kb and each mode's Kc, omega, zeta (Table 1) to a campaign's growth rate
    and dominant wavelength (Section 4.1); None: the case-study site and the embedded
    example campaign."""
    return _build(Tuning, json.loads(_core.tune(
        _inner(site), _path(campaign, "campaign"), damping_ratio,
        damping_ratio_rel_sd)))


def simulate_2d(
    site: Site,
    passes: int,
    profile: Optional[PathLike] = None,
    heights_um: Any = None,
    spacing_m: Optional[float] = None,
    accel: float = 1.0,
    seed: int = 0,
    sd_scale: float = 1.0,
    speed_log: Optional[PathLike] = None,
    snapshot_every: Optional[int] = None,
    method: str = "time",
    band_min_mm: float = 30.0,
    band_max_mm: float = 300.0,
    detrend: bool = False,
) -> Simulation2D:
    """The 2D time-domain model (Sections 2.1, 4.1) with the linear contact: the
    profile (a CSV file, or ``heights_um`` at ``spacing_m``) evolved over ``passes``
    wheelset passes (``accel`` wheelset passes per simulated one); speeds drawn
    from the site's distribution (spread scaled by ``sd_scale``, seeded) or replayed
    from ``speed_log``; ``method`` = time | periodic."""
    h = None if heights_um is None else np.ascontiguousarray(heights_um, dtype=np.float64)
    d = json.loads(_core.simulate_2d(
        _site(site), passes, _path(profile, "profile"), h, spacing_m,
        accel, seed, sd_scale, _path(speed_log, "speed_log"),
        snapshot_every, method, band_min_mm, band_max_mm, detrend))
    return _build(Simulation2D, d, arrays=("history_wheelset_passes", "history_peak_wavelength_m",
                                           "history_peak_um", "final_profile_height_um"))


def simulate_3d(
    site: Optional[Site] = None,
    sets: Optional[int] = None,
    passes: Optional[int] = None,
    accel: Optional[float] = None,
    seed: int = 1,
    sd_scale: float = 1.0,
    dt_s: Optional[float] = None,
    profile: Optional[PathLike] = None,
    wear_calibration: Optional[float] = None,
    estimator: str = "band",
    sleeper_passing: bool = True,
    flange_longitudinal_friction: bool = True,
    wheel_profile: Optional[PathLike] = None,
    rail_profile: Optional[PathLike] = None,
) -> MonteCarlo3D:
    """The 3D bogie-curving model's Monte Carlo (Sections 2.2, 4.2), as
    ``simulate-3d``: ``sets`` x ``passes`` bogie passes at accelerated wear
    ``accel``, step ``dt_s`` (defaults: the site's ``model_3d``); initial low-rail
    profile from a CSV (None: the embedded 3-month example profile, as the CLI, so
    that the defaults are the paper's run, about a minute of CPU; pass few
    ``sets``/``passes`` for a quick look); ``estimator`` = band | peak | fastest | smoothed;
    ``flange_longitudinal_friction=False`` lets the flange slide laterally only;
    ``wheel_profile`` with ``rail_profile`` (transverse CSVs, y_mm,z_mm) give the
    contact geometry. Invalid options raise ``ValueError`` with the library's
    message, which names the CLI flag (``--dt-s`` for ``dt_s``)."""
    d = json.loads(_core.simulate_3d(
        _inner(site), sets, passes, accel, seed, sd_scale, dt_s, _path(profile, "profile"),
        wear_calibration, estimator, sleeper_passing, flange_longitudinal_friction,
        _path(wheel_profile, "wheel_profile"), _path(rail_profile, "rail_profile")))
    return _build(MonteCarlo3D, d, arrays=("set_growth_rates", "wavelengths_m", "mean_growth_spectrum",
                                           "growth_curve_wheelset_passes", "growth_curve_mean",
                                           "growth_curve_ci95"))


def simulate_3d_small_amplitude(
    site: Optional[Site] = None,
    wear_calibration: Optional[float] = None,
    dt_s: Optional[float] = None,
    flange_longitudinal_friction: bool = True,
    wheel_profile: Optional[PathLike] = None,
    rail_profile: Optional[PathLike] = None,
    speed_averaged: bool = False,
) -> SmallAmplitude3D:
    """Small-amplitude growth of one bogie pass at the mean speed: 3D against the 2D
    model from the same modal data (Eq. 19, Eq. 18), with the site's contact and
    decoupled (friction 0.002, no conicity). ``speed_averaged=True`` adds the
    speed-averaged growth of the three models: then ``to_dict()`` holds every key
    of ``simulate-3d --small-amplitude --json`` (tens of seconds of CPU; the
    comparison alone takes about one)."""
    d = json.loads(_core.simulate_3d_small_amplitude(
        _inner(site), wear_calibration, dt_s, flange_longitudinal_friction,
        _path(wheel_profile, "wheel_profile"), _path(rail_profile, "rail_profile"), speed_averaged))
    arrays = ("wavelengths_m", "growth_3d", "growth_2d", "growth_2d_lateral", "growth_2d_frozen",
              "impedance_ratio", "load_sensitivity", "frozen_sensitivity", "steady_depth_m")

    def case(key: str) -> SmallAmplitudeCase:
        return _build(SmallAmplitudeCase, {"speed_m_s": d["speed_m_s"], **d[key]}, arrays)

    rest = {k: v for k, v in d.items() if k not in ("site_contact", "decoupled")}
    return SmallAmplitude3D(site_contact=case("site_contact"), decoupled=case("decoupled"), **rest)


def _path(p: Optional[PathLike], name: str = "path") -> Optional[str]:
    """An optional path argument as text; TypeError naming ``name`` otherwise."""
    return None if p is None else _path_arg(name, p)


def case_study(out_dir: Optional[PathLike] = None,
               progress: Optional[Progress] = None) -> CaseStudy:
    """The paper's case study on the embedded site (a few minutes of CPU): rows
    beside the paper's values and figures as data. ``progress(event)`` gets
    ``{"stage", "stages", "name"}`` before each stage and ``{"stage", "done",
    "total"}`` as simulated passes complete; an exception it raises stops the run
    and is raised here. With ``out_dir``, also writes the
    figures (SVG, PNG), case_study.csv/json and report.html there."""
    d = json.loads(_core.case_study(_path(out_dir, "out_dir"), progress))
    rows = [CaseStudyRow(**r) for r in d["rows"]]
    figures = [
        Figure(**{**f, "series": [Series(label=s["label"], style=s["style"], x=_array(s["x"]), y=_array(s["y"]))
                                  for s in f["series"]]})
        for f in d["figures"]
    ]
    return CaseStudy(site=d["site"], rows=rows, figures=figures, warnings=d["warnings"])


def design(
    site: Optional[Site] = None,
    family: str = "classes",
    classes: int = 2,
    line_speed_kmh: Optional[float] = None,
    min_speed_kmh: Optional[float] = None,
    site_length_m: float = 500.0,
    journey_time_budget_s: Optional[float] = None,
    max_traction_increase: Optional[float] = None,
    compliance: float = 1.0,
    driver_sd_kmh: Optional[float] = None,
    seed: int = 1,
    starts: int = 4,
    pareto_points: int = 6,
    budgets_s: Sequence[float] = (),
    approach_distance_m: float = 70.0,
    stopping_fraction: float = 0.5,
    express_speed_kmh: float = 60.0,
    min_wavelength_m: float = 0.01,
    max_wavelength_m: float = 1.0,
    progress: Optional[Progress] = None,
) -> Design:
    """The speed strategy that minimises Gr (the longest grind interval) within the
    line's limits, as ``corrugation design`` (same arguments, same seed, same
    numbers). ``family``: spread | classes (``classes`` advisory speed classes) |
    band; targets within [``min_speed_kmh``, ``line_speed_kmh``] (default the
    measured mean -/+ 3 sd); the journey-time penalty over ``site_length_m`` (m) at
    most ``journey_time_budget_s`` (s per train); the traction increase of Eq. 4-5
    at most ``max_traction_increase`` (0.01 = 1 %; station ``approach_distance_m``
    upstream, ``stopping_fraction`` stopping, express trains at
    ``express_speed_kmh``); a share ``compliance`` follows; drivers scatter
    ``driver_sd_kmh`` about a target (default the measured sd). Global search:
    ``starts`` seeded particle swarms with local refinement. ``budgets_s``: also the
    best strategy for each budget (s), beside the paper's sd x2 scenarios. None:
    the case-study site. ``progress(event)`` as in :func:`case_study`: ``{"stage",
    "stages", "name"}`` before each search (best strategy, Pareto front,
    journey-time budgets), ``{"stage", "done", "total"}`` in cost evaluations
    (``total`` is the searches' budget). The GIL is released; Ctrl-C (or an
    exception in ``progress``) stops at the next cost evaluation."""
    site = Site.case_study() if site is None else site
    d = json.loads(_core.design(
        _site(site), family, classes, line_speed_kmh, min_speed_kmh, site_length_m,
        journey_time_budget_s, max_traction_increase, compliance, driver_sd_kmh, seed,
        starts, pareto_points, [float(b) for b in budgets_s], approach_distance_m,
        stopping_fraction, express_speed_kmh, min_wavelength_m, max_wavelength_m, progress))
    d["best"] = _build(DesignEvaluation, d["best"])
    return _build(Design, d)


def plan(
    site: Optional[Site] = None,
    campaign: Optional[PathLike] = None,
    growth_rate: Optional[float] = None,
    growth_rate_ci95: Optional[Tuple[float, float]] = None,
    strategy: Union[None, Site, Design] = None,
    initial_amplitude_um: Optional[float] = None,
    limit_amplitude_um: float = 100.0,
    passes_per_year: Optional[float] = None,
    cost_per_grind: float = 1.0,
    horizon_years: float = 10.0,
    tuning_rel_sd: float = 0.1,
    samples: int = 20_000,
    seed: int = 1,
    min_wavelength_m: float = 0.01,
    max_wavelength_m: float = 1.0,
    initial_roughness: Union[None, str, float] = None,
) -> GrindingPlan:
    """Grinding plan with uncertainty, as ``corrugation plan`` (same arguments,
    same seed, same numbers): the measured rate from a field ``campaign`` (TOML),
    or ``growth_rate`` (per pass) with its 95 % interval ``growth_rate_ci95``, or the
    site model's Gr with the tuning uncertainty ``tuning_rel_sd`` (relative sd of
    Kb, Kc, omega, zeta); ``strategy``: a site whose ``[speed]`` is the strategy, or
    a :class:`Design` (its best strategy); amplitudes after grinding (default the
    campaign's fitted start, else ``initial_roughness`` or the site's at the
    dominant wavelength, else 5) and at regrinding (um); traffic (wheelset
    passes a year, default the site's); cost of one grind; horizon (years);
    ``samples`` seeded Monte Carlo draws. None: the case-study site."""
    site = Site.case_study() if site is None else site
    if isinstance(strategy, Design):
        strategy = strategy.best_site()
    ci = None if growth_rate_ci95 is None else tuple(float(x) for x in growth_rate_ci95)
    if ci is not None and len(ci) != 2:
        raise ValueError(f"invalid `growth_rate_ci95`: need (low, high), got {growth_rate_ci95!r}")
    d = json.loads(_core.plan(
        _site(site), _path(campaign, "campaign"), growth_rate, ci,
        _inner(strategy, "strategy"), initial_amplitude_um, limit_amplitude_um, passes_per_year,
        cost_per_grind, horizon_years, tuning_rel_sd, samples, seed, min_wavelength_m,
        max_wavelength_m, _roughness(initial_roughness)))
    strategies = []
    for sp in d["strategies"]:
        band = sp.pop("amplitude", [])
        sp["amplitude"] = {k: _array([b[k] for b in band]) for k in ("years", "p05", "p25", "p50", "p75", "p95")}
        strategies.append(_build(StrategyPlan, sp))
    d["strategies"] = strategies
    return _build(GrindingPlan, d)
