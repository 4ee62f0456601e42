"""Type stubs of the native module ``corrugation._core``.

Structured results are JSON text with the CLI's ``--json`` keys; the package
``corrugation`` parses them into frozen dataclasses. Units are in the names.
"""

from typing import Any, Callable, Optional, Tuple

from typing_extensions import final

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "Site", "speed_summary", "speed_pdf", "growth_rate", "growth_spectrum", "control", "compliance",
    "traction", "creep", "speed_stats", "read_speed_log", "fit_receptance", "analyse_campaign", "tune",
    "simulate_2d", "simulate_3d", "simulate_3d_small_amplitude", "case_study", "design", "plan",
    "screen_network_local", "screen_plan", "screen_batch", "ScreenPlan", "lock_folder",
    "FolderLockHandle", "__version__",
]

@final
class Site:
    """A validated site (the TOML site file of docs/site-file.md)."""

    @staticmethod
    def from_toml(path: str) -> "Site": ...
    @staticmethod
    def case_study() -> "Site": ...
    @staticmethod
    def from_toml_str(text: str, base_dir: Optional[str] = None, source: str = "<string>") -> "Site": ...
    @staticmethod
    def from_json(text: str, base_dir: Optional[str] = None, source: str = "<dict>") -> "Site": ...
    def to_json(self) -> str: ...
    def to_toml(self) -> str: ...
    @property
    def notes(self) -> list[str]: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def wheelset_passes_per_year(self) -> Optional[float]: ...
    @property
    def mean_speed_kmh(self) -> float: ...
    @property
    def sd_speed_kmh(self) -> float: ...

def speed_summary(speed_json: str, base_dir: Optional[str] = None) -> Tuple[float, float]: ...
def speed_pdf(speed_json: str, speeds_kmh: npt.NDArray[np.float64], base_dir: Optional[str] = None) -> npt.NDArray[np.float64]: ...
def growth_rate(site: Site, min_wavelength_m: float = 0.01, max_wavelength_m: float = 1.0) -> str: ...
def growth_spectrum(site: Site, wavelengths_m: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
def control(site: Site, sd_scale: float = 2.0, target: Optional[Site] = None, compliance: float = 1.0,
            initial_amplitude_um: Optional[float] = None, limit_amplitude_um: float = 100.0,
            min_wavelength_m: float = 0.01, max_wavelength_m: float = 1.0,
            initial_roughness: Optional[str] = None) -> str: ...
def compliance(site: Site, sd_scale: float = 2.0, target: Optional[Site] = None, steps: int = 11,
               min_wavelength_m: float = 0.01, max_wavelength_m: float = 1.0) -> str: ...
def traction(site: Site, sd_scale: float = 2.0, target: Optional[Site] = None,
             approach_distance_m: float = 70.0, stopping_fraction: float = 0.5,
             stopping_speed_kmh: float = 0.0, express_speed_kmh: float = 60.0,
             station_sd_kmh: Optional[float] = None) -> str: ...
def creep(law: str = "fastsim", xi: float = 0.0, eta: float = ..., phi_per_m: float = 0.625,
          normal_force_n: float = 82e3, a_m: float = 8e-3, b_m: float = 4e-3, mu: float = 0.3,
          shear_modulus_pa: float = 82e9, poisson_ratio: float = 0.28, speed_m_s: float = 15.0,
          grid: int = 40, bound: str = "parabolic", polach_set: str = "dry",
          fastsim_variant: str = "corrected") -> str: ...
def speed_stats(speeds_kmh: npt.NDArray[np.float64], file: Optional[str] = None,
                site: Optional[Site] = None) -> str: ...
def read_speed_log(path: str) -> npt.NDArray[np.float64]: ...
def fit_receptance(frequency_hz: npt.NDArray[np.float64], receptance_m_per_n: npt.NDArray[np.complex128],
                   modes: int = 5) -> str: ...
def analyse_campaign(campaign: Optional[str] = None, site: Optional[Site] = None, limit_um: float = 100.0,
                     band_pass_short_mm: float = 30.0, band_pass_long_mm: float = 300.0,
                     en15610: bool = False, remove_spikes: bool = False,
                     curvature_filter: bool = False, en15610_spectrum: bool = False) -> str: ...
def tune(site: Optional[Site] = None, campaign: Optional[str] = None, damping_ratio: Optional[float] = None,
         damping_ratio_rel_sd: float = 0.1) -> str: ...
def simulate_2d(site: Site, passes: int, profile: Optional[str] = None,
                heights_um: Optional[npt.NDArray[np.float64]] = None, spacing_m: Optional[float] = None,
                accel: float = 1.0, seed: int = 0, sd_scale: float = 1.0, speed_log: Optional[str] = None,
                snapshot_every: Optional[int] = None, method: str = "time", band_min_mm: float = 30.0,
                band_max_mm: float = 300.0, detrend: bool = False) -> str: ...
def simulate_3d(site: Optional[Site] = None, sets: Optional[int] = None, passes: Optional[int] = None,
                accel: Optional[float] = None, seed: int = 1, sd_scale: float = 1.0,
                dt_s: Optional[float] = None, profile: Optional[str] = None,
                wear_calibration: Optional[float] = None, estimator: str = "band",
                sleeper_passing: bool = True, flange_longitudinal_friction: bool = True,
                wheel_profile: Optional[str] = None, rail_profile: Optional[str] = None) -> str: ...
def simulate_3d_small_amplitude(site: Optional[Site] = None, wear_calibration: Optional[float] = None,
                                dt_s: Optional[float] = None, flange_longitudinal_friction: bool = True,
                                wheel_profile: Optional[str] = None, rail_profile: Optional[str] = None,
                                speed_averaged: bool = False) -> str: ...
def case_study(out_dir: Optional[str] = None,
               progress: Optional[Callable[[dict[str, Any]], Any]] = None) -> str: ...
def design(site: Site, family: str = "classes", classes: int = 2, line_speed_kmh: Optional[float] = None,
           min_speed_kmh: Optional[float] = None, site_length_m: float = 500.0,
           journey_time_budget_s: Optional[float] = None, max_traction_increase: Optional[float] = None,
           compliance: float = 1.0, driver_sd_kmh: Optional[float] = None, seed: int = 1, starts: int = 4,
           pareto_points: int = 6, budgets_s: list[float] = ..., approach_distance_m: float = 70.0,
           stopping_fraction: float = 0.5, express_speed_kmh: float = 60.0,
           min_wavelength_m: float = 0.01, max_wavelength_m: float = 1.0,
           progress: Optional[Callable[[dict[str, Any]], Any]] = None) -> str: ...
def plan(site: Site, campaign: Optional[str] = None, growth_rate: Optional[float] = None,
         growth_rate_ci95: Optional[Tuple[float, float]] = None, strategy_site: Optional[Site] = None,
         initial_amplitude_um: Optional[float] = None, limit_amplitude_um: float = 100.0,
         passes_per_year: Optional[float] = None, cost_per_grind: float = 1.0, horizon_years: float = 10.0,
         tuning_rel_sd: float = 0.1, samples: int = 20000, seed: int = 1,
         min_wavelength_m: float = 0.01, max_wavelength_m: float = 1.0,
         initial_roughness: Optional[str] = None) -> str: ...
def screen_network_local(network_csv: str, strategies_toml: Optional[str] = None, types: Optional[str] = None,
                         initial_amplitude_um: Optional[float] = None, limit_amplitude_um: float = 100.0,
                         grind_cost_per_m: Optional[float] = None, node_step_kmh: float = ...,
                         out_dir: Optional[str] = None, threads: Optional[int] = None,
                         data_root: Optional[str] = None, wait_for_lock: bool = False,
                         progress: Optional[Callable[[dict[str, Any]], Any]] = None,
                         initial_roughness: Optional[str] = None) -> str: ...
def screen_plan(network_csv: str, types: Optional[str] = None, node_step_kmh: float = ...,
                analytic_chunk: int = 0, target_tasks: int = 8,
                data_root: Optional[str] = None) -> ScreenPlan: ...
def screen_batch(rows: bytes, strategies_toml: Optional[str], types: Optional[str] = None,
                 initial_amplitude_um: Optional[float] = None, limit_amplitude_um: float = 100.0,
                 grind_cost_per_m: Optional[float] = None, node_step_kmh: float = ...,
                 threads: Optional[int] = ..., cache_dir: Optional[str] = None,
                 store_dir: Optional[str] = None, network_csv: Optional[str] = None,
                 data_root: Optional[str] = None, initial_roughness: Optional[str] = None,
                 stop_when: Optional[Callable[[], bool]] = None) -> bytes: ...

@final
class ScreenPlan:
    """The client's side of a distributed screen: the network and its batches."""

    def __len__(self) -> int: ...
    def rows(self, index: int) -> bytes: ...
    def assemble(self, parts: list[bytes], out_dir: Optional[str] = None) -> str: ...

@final
class FolderLockHandle:
    """A held lock on a screening folder."""

    def release(self) -> None: ...

def lock_folder(folder: str, wait: bool = False) -> FolderLockHandle: ...
