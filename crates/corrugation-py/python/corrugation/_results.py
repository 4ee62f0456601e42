"""The results of the package's functions: frozen dataclasses whose ``to_dict()``
gives exactly the keys of the command line's ``--json`` output (fields that the
CLI does not print are attributes only) and whose ``repr`` is one line of headline
numbers. Every array is a read-only ``numpy.ndarray``."""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, Dict, List, Mapping, Optional, Sequence, Tuple, cast

import numpy as np

if TYPE_CHECKING:
    from ._site import Site

#: Field metadata: an attribute the CLI's ``--json`` does not print (the
#: package's extra), so not a key of ``to_dict()``.
PY_ONLY: Dict[str, Any] = {"cli": False}
#: Field metadata: a key the CLI prints only where it applies (absent, not null):
#: left out of ``to_dict()`` when None.
OMIT_NONE: Dict[str, Any] = {"omit_none": True}


def _plain(v: Any) -> Any:
    """``v`` as JSON-ready values: arrays as lists, nested results as dicts."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, _Result):
        return v.to_dict()
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    return v


def _short(v: Any) -> str:
    """A value in a one-line ``repr``."""
    if isinstance(v, bool) or v is None:
        return repr(v)
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.4g}"
    if isinstance(v, np.ndarray):
        return f"array(n={v.size})"
    if isinstance(v, (list, tuple, dict)):
        return f"[{len(v)} items]"
    text = repr(v)
    return text if len(text) <= 40 else text[:37] + "..."


class _Result:
    """Mixin of the result dataclasses: ``to_dict()`` with the keys of the CLI's
    ``--json`` (arrays as lists, nested results as dicts: JSON-ready) and a one-line
    ``repr`` of the headline fields (``_headline``: attribute names, dotted for a
    nested value, ``#name`` for a count, ``label=#name`` for a count named
    ``label``)."""

    _headline: ClassVar[Tuple[str, ...]] = ()

    def to_dict(self) -> Dict[str, Any]:
        out: Dict[str, Any] = {}
        for f in dataclasses.fields(cast(Any, self)):
            v = getattr(self, f.name)
            if f.metadata.get("cli") is False or (v is None and f.metadata.get("omit_none")):
                continue
            out[f.name] = _plain(v)
        return out

    def __repr__(self) -> str:
        parts = []
        for entry in self._headline:
            label, _, name = entry.rpartition("=")
            count = name.startswith("#")
            value: Any = self
            for attr in name.lstrip("#").split("."):
                value = getattr(value, attr)
            label = label or name.lstrip("#")
            parts.append(f"{label}={len(value)}" if count else f"{label}={_short(value)}")
        return f"{type(self).__name__}({', '.join(parts)})"


def _readonly(a: np.ndarray) -> np.ndarray:
    """``a`` made read-only (every array the package returns is)."""
    a.setflags(write=False)
    return a


def _array(v: Any, dtype: Any = float) -> np.ndarray:
    return _readonly(np.asarray([np.nan if x is None else x for x in v], dtype=dtype))


def _build(cls: Any, d: Mapping[str, Any], arrays: Sequence[str] = ()) -> Any:
    """``cls`` from the dict ``d`` (unknown keys kept in ``extra``)."""
    names = {f.name for f in dataclasses.fields(cls)}
    kw = {k: (_array(v) if k in arrays else v) for k, v in d.items() if k in names}
    if "extra" in names:
        kw["extra"] = {k: v for k, v in d.items() if k not in names}
    return cls(**kw)


@dataclass(frozen=True, repr=False)
class GrowthRate(_Result):
    """Gr = max over wavelength of the expected growth G (Eq. 3, 23).

    growth_rate: per wheelset pass; dominant_wavelength_m: m; dominant_frequency_hz:
    Hz at the mean speed; mean/sd_speed_kmh: km/h; annual_rate: Gr x passes a year
    (None without traffic).
    """

    _headline = ('growth_rate', 'dominant_wavelength_m', 'peak_at_range_edge')

    site: str
    growth_rate: float
    dominant_wavelength_m: float
    dominant_frequency_hz: float
    mean_speed_kmh: float
    sd_speed_kmh: float
    annual_rate: Optional[float]
    #: True when the maximum sits on an end of the wavelength range (Gr is then
    #: only the largest value inside it; a RangeEdgeWarning is issued).
    peak_at_range_edge: bool = False


class Note(UserWarning):
    """Something the user should know that is not an error (the CLI's ``note:``
    lines), e.g. mixture weights normalised to sum to 1."""


class RangeEdgeWarning(UserWarning):
    """The maximum of G(lambda) lies on an end of the searched wavelength range:
    the true maximum is outside it (the CLI's warning; widen the range)."""


def _warn_range_edge(d: Dict[str, Any]) -> None:
    for message in d.pop("warnings", []):
        warnings.warn(message, RangeEdgeWarning, stacklevel=3)


@dataclass(frozen=True, repr=False)
class ScenarioGrowth(_Result):
    """Growth under one distribution: Gr (per pass), dominant wavelength (m) and
    frequency (Hz), wheelset passes and years from the initial to the limit amplitude,
    annual rate Gr x n_year, and whether the maximum is on an end of the range."""

    _headline = ('growth_rate', 'dominant_wavelength_m', 'years_to_limit')

    growth_rate: float
    dominant_wavelength_m: float
    dominant_frequency_hz: float
    passes_to_limit: float
    years_to_limit: Optional[float]
    annual_rate: Optional[float]
    #: True when the maximum sits on an end of the wavelength range (Gr is then a
    #: lower bound of the true maximum).
    peak_at_range_edge: bool = False


@dataclass(frozen=True, repr=False)
class ControlStudy(_Result):
    """Baseline against controlled distribution (Section 5): grind-interval factor
    ln(1+Gr_base)/ln(1+Gr_ctrl), cost saving 1 - 1/factor, growth-rate reduction."""

    _headline = ('baseline.growth_rate', 'controlled.growth_rate', 'grind_interval_factor', 'peak_at_range_edge')

    site: str
    compliance: float
    baseline: ScenarioGrowth
    controlled: ScenarioGrowth
    grind_interval_factor: float
    grinding_cost_saving_fraction: float
    growth_rate_reduction_fraction: float
    #: Either distribution's maximum on an end of the wavelength range.
    peak_at_range_edge: bool = False
    initial_amplitude_um: Optional[float] = None
    #: The start after grinding (um) and where it came from (``given``,
    #: ``campaign``, ``initial_roughness`` or ``default``), as ``--json``.
    initial_amplitude_source: str = "default"
    #: With ``initial_roughness``: the spectrum, where it was named and the
    #: wavelength (m) it was read at.
    initial_roughness: Optional[str] = dataclasses.field(default=None, metadata={"omit_none": True})
    initial_roughness_origin: Optional[str] = dataclasses.field(default=None, metadata={"omit_none": True})
    initial_roughness_wavelength_m: Optional[float] = dataclasses.field(
        default=None, metadata={"omit_none": True})


@dataclass(frozen=True, repr=False)
class CompliancePoints(_Result):
    """Gr (per pass) and dominant wavelength (m) against driver compliance (0-1), Fig. 15."""

    _headline = ('site', 'points=#compliance', 'peak_at_range_edge')

    site: str
    compliance: np.ndarray
    growth_rate: np.ndarray
    dominant_wavelength_m: np.ndarray
    #: Per point: its maximum on an end of the wavelength range.
    peak_at_range_edge_points: np.ndarray = dataclasses.field(
        default_factory=lambda: _array([], dtype=bool))
    #: Any point's maximum on an end of the wavelength range.
    peak_at_range_edge: bool = False

    def to_dict(self) -> Dict[str, Any]:
        """The keys of ``compliance --json``: ``site``, ``points`` (one dict a
        compliance value) and ``peak_at_range_edge``."""
        points = [
            {"compliance": float(c), "growth_rate": float(g), "dominant_wavelength_m": float(w),
             "peak_at_range_edge": bool(e)}
            for c, g, w, e in zip(self.compliance, self.growth_rate, self.dominant_wavelength_m,
                                  self.peak_at_range_edge_points)
        ]
        return {"site": self.site, "points": points, "peak_at_range_edge": self.peak_at_range_edge}


@dataclass(frozen=True, repr=False)
class Traction(_Result):
    """Mean |acceleration| (m/s^2) between station and site before and after the
    change of distribution (Section 6.1, Eq. 4, 5)."""

    _headline = ('uncontrolled_mean_abs_accel_m_s2', 'controlled_mean_abs_accel_m_s2', 'relative_increase')

    site: str
    approach_distance_m: float
    station: Dict[str, float]
    uncontrolled_mean_abs_accel_m_s2: float
    controlled_mean_abs_accel_m_s2: float
    relative_increase: float


@dataclass(frozen=True, repr=False)
class CreepForces(_Result):
    """Creep forces on the wheel (N), spin moment (N m), frictional power (W)."""

    _headline = ('law', 'fx_n', 'fy_n', 'mz_nm')

    law: str
    fx_n: float
    fy_n: float
    mz_nm: float
    frictional_power_w: float
    longitudinal_power_w: float
    lateral_power_w: float
    spin_power_w: float
    fx_over_mu_fn: float
    fy_over_mu_fn: float
    #: Kalker's coefficients c11, c22, c23, c33 (exact) and c33_simplified (FASTSIM's).
    kalker: Dict[str, float]
    #: FASTSIM only (the CLI prints these keys only for FASTSIM): the power
    #: integrated over the patch (W), the traction bound, the grid and the variant.
    patch_power_w: Optional[float] = dataclasses.field(default=None, metadata=OMIT_NONE)
    bound: Optional[str] = dataclasses.field(default=None, metadata=OMIT_NONE)
    grid: Optional[int] = dataclasses.field(default=None, metadata=OMIT_NONE)
    fastsim_variant: Optional[str] = dataclasses.field(default=None, metadata=OMIT_NONE)


@dataclass(frozen=True, repr=False)
class SpeedStats(_Result):
    """Speed-log statistics (km/h): Section 3, Fig. 6."""

    _headline = ('n', 'mean_kmh', 'sd_kmh')

    n: int
    mean_kmh: float
    sd_kmh: float
    min_kmh: float
    max_kmh: float
    quantiles_kmh: List[Dict[str, float]]
    kde_bandwidth_kmh: float
    kde_bandwidth_rule: str
    normal_fit: Dict[str, float]
    #: The speed-log file (None for an array of speeds).
    file: Optional[str] = dataclasses.field(default=None, metadata=OMIT_NONE)
    #: With ``site=``: the site's distribution beside the log (name, in words, km/h).
    site: Optional[Dict[str, Any]] = dataclasses.field(default=None, metadata=OMIT_NONE)


@dataclass(frozen=True, repr=False)
class ReceptanceFit(_Result):
    """Modal fit of a receptance: modes (mass_kg, stiffness_n_per_m,
    damping_ns_per_m, natural_frequency_hz, damping_ratio, ...), RMS relative residual."""

    _headline = ('#modes', 'rms_relative_residual', 'converged')

    modes: List[Dict[str, Any]]
    rms_relative_residual: float
    points: int
    converged: bool
    termination: str
    weighting: str

    @property
    def natural_frequency_hz(self) -> np.ndarray:
        """Natural frequency of each fitted mode (Hz)."""
        return _array([m["natural_frequency_hz"] for m in self.modes])

    @property
    def damping_ratio(self) -> np.ndarray:
        """Damping ratio of each fitted mode (-)."""
        return _array([m["damping_ratio"] for m in self.modes])


@dataclass(frozen=True, repr=False)
class FieldAnalysis(_Result):
    """Field campaign (Section 3, Eq. 1): FFT-peak and third-octave growth rates
    (per wheelset pass), dominant wavelength (m), the measurements; keys of
    ``field --json``."""

    _headline = ('growth_rate_fft', 'dominant_wavelength_m', '#measurements')

    dominant_wavelength_m: float
    dominant_band_centre_wavelength_m: float
    growth_rate_fft: float
    growth_rate_fft_ci95: Optional[List[float]]
    growth_rate_third_octave: float
    growth_rate_third_octave_ci95: Optional[List[float]]
    annual_rate_fft: Optional[float]
    passes_to_limit_fft: Optional[float]
    years_to_limit_fft: Optional[float]
    limit_amplitude_um: float
    wheelset_passes_per_year: Optional[float]
    band_pass_mm: List[float]
    fft: Dict[str, Any]
    third_octave: Dict[str, Any]
    measurements: List[Dict[str, Any]]
    campaign: Optional[str]
    campaign_name: Optional[str]
    #: A campaign by date: the date its passes are counted from (ISO 8601).
    grinding_date: Optional[str] = dataclasses.field(default=None, metadata={"omit_none": True})

    @property
    def wheelset_passes(self) -> np.ndarray:
        """Wheelset passes since grinding of each measurement."""
        return _array([m["wheelset_passes"] for m in self.measurements])

    @property
    def fft_peak_um(self) -> np.ndarray:
        """FFT peak amplitude of each measurement (um)."""
        return _array([m["fft_peak_um"] for m in self.measurements])


@dataclass(frozen=True, repr=False)
class Tuning(_Result):
    """Kb and each mode's Kc, omega (rad/s), zeta tuned to the field data (Section
    4.1, Table 1), with standard deviations, identifiability and residuals; keys of
    ``tune --json`` plus ``tuned_site_toml``."""

    _headline = ('kb', 'growth_rate', 'dominant_wavelength_m')

    kb: float
    kb_sd: Optional[float]
    kb_identified: bool
    modes: List[Dict[str, Any]]
    not_identified: List[str]
    residuals: List[Dict[str, Any]]
    growth_rate: float
    dominant_wavelength_m: float
    field: Dict[str, float]
    termination: str
    #: Max and rms normalised residual, a regular stop, and ``acceptable`` (every
    #: residual within 1 and a regular stop; the CLI exits 1 otherwise).
    fit_quality: Dict[str, Any]
    #: The tuned site file (TOML; not in ``tune --json``: the CLI writes it with
    #: ``--write-site``).
    tuned_site_toml: str = dataclasses.field(metadata=PY_ONLY)

    def tuned_site(self) -> "Site":
        """The site with its [model] replaced by the tuned one."""
        from ._site import Site

        return Site.from_toml_str(self.tuned_site_toml)


@dataclass(frozen=True, repr=False)
class Simulation2D(_Result):
    """2D time-domain run: growth rate of the dominant component (per wheelset pass),
    peaks (um), the peak history and the final profile (heights in um)."""

    _headline = ('passes', 'peak_growth_rate', 'dominant_wavelength_m')

    passes: float
    simulated_passes: int
    accel: float
    peak_growth_rate: float
    endpoint_growth_rate: float
    dominant_wavelength_m: float
    initial_peak_um: float
    final_peak_um: float
    analytic_growth_rate: Optional[float]
    analytic_growth_at_dominant_wavelength: Optional[float]
    accel_relative_bias: float
    speed_sampling_relative_sd: float
    analysis_start_m: float
    contact: str
    path: str
    history_wheelset_passes: np.ndarray
    history_peak_wavelength_m: np.ndarray
    history_peak_um: np.ndarray
    final_profile_start_m: float
    final_profile_spacing_m: float
    final_profile_height_um: np.ndarray


@dataclass(frozen=True, repr=False)
class MonteCarlo3D(_Result):
    """3D Monte Carlo: the keys of ``simulate-3d --json`` (growth rate per wheelset
    pass with its 95 % CI half-width, per-set rates, dominant wavelength (m),
    frictional power shares, the steady state at the mean speed, the run's
    settings, the analytic rate at the same distribution), plus the mean growth
    spectrum over the band, the per-set pass speeds (km/h) and Fig. 11's growth
    curve (dominant amplitude / initial, mean over sets and 95 % CI half-width,
    against wheelset passes)."""

    _headline = ('growth_rate', 'growth_rate_ci95', 'dominant_wavelength_m', 'sets')

    growth_rate: float
    growth_rate_ci95: Optional[float]
    set_growth_rates: np.ndarray
    dominant_wavelength_m: float
    fastest_growth_wavelength_m: float
    fastest_growth_rate: float
    lateral_frictional_power_fraction: float
    lateral_frictional_energy_fraction: float
    steady_state: Dict[str, Any]
    sets: int
    bogie_passes_per_set: int
    accelerated_wear_factor: float
    wheelset_passes_represented: float
    sd_scale: float
    time_step_s: float
    wear_calibration: float
    sleeper_passing: bool
    estimator: str
    profile: str
    analytic_growth_rate: Optional[float]
    contact_geometry: Optional[Dict[str, Any]]
    run_time_s: float
    wheelset_passes_per_bogie_pass: float
    wavelengths_m: np.ndarray
    mean_growth_spectrum: np.ndarray
    dominant_bin: int
    accel: float
    seed: int
    set_speeds_kmh: List[List[float]]
    growth_curve_wheelset_passes: np.ndarray
    growth_curve_mean: np.ndarray
    growth_curve_ci95: np.ndarray
    # Issue 20: where the estimate was read, the uncalibrated rate, the calibration
    # this run implies and the loop length (docs/json.md).
    estimate_band_m: Optional[List[float]] = None
    estimate_bins: Optional[List[int]] = None
    growth_rate_uncalibrated: Optional[float] = None
    field_calibration: Optional[Dict[str, Any]] = None
    loop_length_m: Optional[float] = None


@dataclass(frozen=True, repr=False)
class SmallAmplitudeCase(_Result):
    """Small-amplitude growth per wheelset pass against wavelength (m): 3D, 2D Eq. 19
    (constant lateral force), 2D Eq. 18, 2D frozen creepage, with their peaks and
    shape correlations; Fig. 16 ratio; contact damping (N s/m); speed (m/s)."""

    _headline = ('speed_m_s', 'peak_growth_3d', 'peak_wavelength_3d_m')

    speed_m_s: float
    wavelengths_m: np.ndarray
    growth_3d: np.ndarray
    growth_2d: np.ndarray
    growth_2d_lateral: np.ndarray
    growth_2d_frozen: np.ndarray
    impedance_ratio: np.ndarray
    contact_damping_ns_per_m: float
    load_sensitivity: np.ndarray
    frozen_sensitivity: np.ndarray
    steady_depth_m: np.ndarray
    peak_wavelength_3d_m: float
    peak_growth_3d: float
    peak_wavelength_2d_m: float
    peak_growth_2d: float
    peak_wavelength_2d_lateral_m: float
    peak_growth_2d_lateral: float
    peak_wavelength_2d_frozen_m: float
    peak_growth_2d_frozen: float
    shape_correlation_3d_2d: float
    shape_correlation_3d_2d_lateral: float
    shape_correlation_3d_2d_frozen: float


@dataclass(frozen=True, repr=False)
class SmallAmplitude3D(_Result):
    """The small-amplitude comparison with the site's contact (``site_contact``,
    also ``full``) and decoupled, the contact geometry from the transverse profiles
    (None: the site's), the mean speed (m/s); with ``speed_averaged=True`` also the
    speed grid and the speed-averaged rows of ``simulate-3d --small-amplitude``
    (None otherwise)."""

    _headline = ('speed_m_s', 'site_contact.peak_growth_3d', 'decoupled.peak_growth_3d')

    contact_geometry: Optional[Dict[str, Any]]
    speed_m_s: float
    site_contact: SmallAmplitudeCase
    decoupled: SmallAmplitudeCase
    speed_grid_kmh: Optional[List[float]] = None
    speed_grid_dropped_kmh: Optional[List[float]] = None
    speed_grid_dropped_reasons: Optional[List[str]] = None
    speed_grid_mass_outside_2sd: Optional[float] = None
    speed_averaged: Optional[List[Dict[str, Any]]] = None

    @property
    def full(self) -> SmallAmplitudeCase:
        """The site-contact case (its name before ``site_contact``)."""
        return self.site_contact


@dataclass(frozen=True, repr=False)
class CaseStudyRow(_Result):
    """One quantity of the case study beside the paper's value."""

    _headline = ('quantity', 'this_tool', 'paper', 'unit')

    quantity: str
    this_tool: Optional[float]
    paper: Optional[float]
    unit: str
    note: str
    section: str

    @property
    def relative_difference(self) -> Optional[float]:
        """(this tool - paper) / paper, or None."""
        if self.paper in (None, 0) or self.this_tool is None:
            return None
        return self.this_tool / self.paper - 1.0


@dataclass(frozen=True, repr=False)
class Series(_Result):
    _headline = ('label', 'points=#x')

    label: str
    style: str
    x: np.ndarray
    y: np.ndarray


@dataclass(frozen=True, repr=False)
class Figure(_Result):
    """A figure as data: name (file stem), section, caption, axis labels with units,
    log axes, series of (x, y) arrays."""

    _headline = ('name', '#series')

    name: str
    section: str
    caption: str
    title: str
    x_label: str
    y_label: str
    x_log: bool
    y_log: bool
    series: List[Series]


@dataclass(frozen=True, repr=False)
class CaseStudy(_Result):
    """The case study: rows (quantity, this tool, paper, unit, note, section) and
    figures as data."""

    _headline = ('site', '#rows', '#figures', '#warnings')

    site: str
    rows: List[CaseStudyRow]
    figures: List[Figure]
    warnings: List[str]

    def row(self, quantity: str) -> CaseStudyRow:
        """The row named ``quantity`` (KeyError if none)."""
        for r in self.rows:
            if r.quantity == quantity:
                return r
        raise KeyError(quantity)

    def figure(self, name: str) -> Figure:
        """The figure named ``name`` (KeyError if none)."""
        for f in self.figures:
            if f.name == name:
                return f
        raise KeyError(name)


@dataclass(frozen=True, repr=False)
class DesignEvaluation(_Result):
    """A speed strategy evaluated under the limits (``design --json``'s ``best``):
    Gr per wheelset pass, dominant wavelength (m) and frequency (Hz), mean
    journey-time penalty E[L/V] - E[L/V]_measured (s per train over the site), the
    relative increase of the mean |acceleration| of Eq. 4-5 (0.01 = 1 %), the
    grind-interval factor ln(1+Gr_base)/ln(1+Gr), the cost saving 1 - 1/factor, the
    share of trains that follow, whether every limit holds, the strategy's
    parameters (speeds in km/h) and its ``[speed]`` table (km/h)."""

    _headline = ('growth_rate', 'grind_interval_factor', 'within_limits')

    growth_rate: float
    dominant_wavelength_m: float
    dominant_frequency_hz: float
    journey_time_penalty_s: float
    traction_relative_increase: float
    grind_interval_factor: float
    grinding_cost_saving_fraction: float
    compliance: float
    within_limits: bool
    strategy: Dict[str, Any]
    speed: Dict[str, Any]


@dataclass(frozen=True, repr=False)
class Design(_Result):
    """The speed strategy that slows corrugation most within the limits (the
    ``design`` command; keys of ``design --json``): limits (km/h, m, s), the
    measured traffic's ``baseline`` (growth_rate per pass, dominant_wavelength_m,
    journey_time_s, mean_abs_accel_m_s2), the ``best`` strategy, the Pareto front
    of Gr against the journey-time penalty (s), one row per journey-time budget
    with the paper's scenarios, the number of model evaluations, and the site with
    the best ``[speed]`` section as TOML (what ``--write-site`` writes)."""

    _headline = ('family', 'best.growth_rate', 'best.grind_interval_factor', '#pareto')

    site: str
    family: str
    limits: Dict[str, Any]
    baseline: Dict[str, float]
    best: DesignEvaluation
    pareto: List[Dict[str, float]]
    budgets: List[Dict[str, Any]]
    evaluations: int
    #: The site with the best ``[speed]`` (TOML; not in ``design --json``: the CLI
    #: writes it with ``--write-site``).
    best_site_toml: str = dataclasses.field(metadata=PY_ONLY)

    def best_site(self) -> "Site":
        """The site with its ``[speed]`` replaced by the best strategy's."""
        from ._site import Site

        return Site.from_toml_str(self.best_site_toml)

    @property
    def pareto_journey_time_penalty_s(self) -> np.ndarray:
        """Journey-time penalty of each Pareto point (s per train)."""
        return _array([p["journey_time_penalty_s"] for p in self.pareto])

    @property
    def pareto_growth_rate(self) -> np.ndarray:
        """Minimum Gr (per wheelset pass) of each Pareto point."""
        return _array([p["growth_rate"] for p in self.pareto])


@dataclass(frozen=True, repr=False)
class StrategyPlan(_Result):
    """The grinding plan of one strategy: grind interval and the dates of the 1st,
    2nd, ... grind within the horizon (years; quantiles p05, p25, p50, p75, p95,
    None where unbounded), expected annual cost E[cost/T] with its quantiles, the
    expected annual saving against the measured traffic and its fraction, the
    expected grinds in the horizon, ln r of the growth-rate ratio with its sd, and
    the amplitude band (``amplitude``: ``years`` and the quantiles ``p05`` ...
    ``p95`` in m, arrays; the figure's data, not in ``plan --json``)."""

    _headline = ('name', 'annual_cost', 'saving_fraction')

    name: str
    grind_interval_years: Dict[str, Optional[float]]
    grind_dates_years: List[Dict[str, Optional[float]]]
    annual_cost: float
    annual_cost_quantiles: Dict[str, Optional[float]]
    annual_saving: float
    saving_fraction: float
    grinds_in_horizon: float
    growth_log_ratio: float
    growth_log_ratio_sd: float
    amplitude: Dict[str, np.ndarray] = dataclasses.field(default_factory=dict, metadata=PY_ONLY)


@dataclass(frozen=True, repr=False)
class GrindingPlan(_Result):
    """Grinding plan with uncertainty (the ``plan`` command; keys of ``plan
    --json``): per strategy (``measured`` first) the grind dates with their bands
    and the annual cost and saving; the measured rate's source and its law
    (``field``: log_slope = ln(1+Gr) per pass, its standard error, Student-t
    degrees of freedom), amplitudes (um), traffic (wheelset passes a year), the
    tuning uncertainty and the assumptions."""

    _headline = ('site', 'growth_rate_source', '#strategies')

    site: str
    growth_rate_source: str
    field: Dict[str, Any]
    initial_amplitude_um: float
    limit_amplitude_um: float
    passes_per_year: float
    tuning_rel_sd: float
    strategies: List[StrategyPlan]
    assumptions: List[str]
    #: The start after grinding (um) and where it came from (``given``,
    #: ``campaign``, ``initial_roughness`` or ``default``), as ``--json``.
    initial_amplitude_source: str = "default"
    #: With ``initial_roughness``: the spectrum, where it was named and the
    #: wavelength (m) it was read at.
    initial_roughness: Optional[str] = dataclasses.field(default=None, metadata={"omit_none": True})
    initial_roughness_origin: Optional[str] = dataclasses.field(default=None, metadata={"omit_none": True})
    initial_roughness_wavelength_m: Optional[float] = dataclasses.field(
        default=None, metadata={"omit_none": True})

    def strategy(self, name: str) -> StrategyPlan:
        """The plan of the strategy ``name`` (KeyError if none)."""
        for s in self.strategies:
            if s.name == name:
                return s
        raise KeyError(name)
