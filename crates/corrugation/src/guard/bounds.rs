//! The ranges of the commands' numeric options, in the units their names state.
//! Each range is the physically meaningful one, or the one the model's data cover;
//! the library's own checks (site keys) agree where both exist.

use super::{closed, list, open_below, Bound};

/// Every command (an entry naming the command takes precedence).
const ALL: &[&str] = &["*"];
/// Largest seed (`u64::MAX`, as f64 rounds it: every u64 is below).
const SEED_MAX: f64 = u64::MAX as f64;
/// Amplitudes: 1 nm (below the roughness of a ground rail; 5e-324 µm gave no
/// result at all) up to 10 mm (the limit of a ground rail is 100 µm).
const AMPLITUDE_MAX_UM: f64 = 1e4;
/// Wavelengths searched or band limits: 1 mm to 100 m (corrugation is 20–1000 mm;
/// a site whose mode lies below a few hertz peaks at tens of metres, and its search
/// range must be able to reach it).
const WAVELENGTH_MM: (f64, f64) = (1.0, 1e5);
/// Speeds of trains (km/h): the plausible range of the site file's speeds.
const SPEED_MAX_KMH: f64 = 1000.0;
/// Growth rate per wheelset pass: the case study's is 8.7e-6; 1e-3 per pass would
/// multiply the amplitude by e in a thousand passes.
const GROWTH_RATE_MAX: f64 = 1e-3;

const fn wavelength(commands: &'static [&'static str], key: &'static str) -> Bound {
    closed(commands, key, "mm", WAVELENGTH_MM.0, WAVELENGTH_MM.1)
}

const fn amplitude(commands: &'static [&'static str], key: &'static str) -> Bound {
    closed(commands, key, "µm", 1e-3, AMPLITUDE_MAX_UM)
}

const fn seed(commands: &'static [&'static str], key: &'static str) -> Bound {
    closed(commands, key, "", 0.0, SEED_MAX)
}

/// Every numeric option's range (see [`super::bound`] for the lookup order).
pub const BOUNDS: &[Bound] = &[
    // Shared by several commands.
    wavelength(ALL, "min_wavelength_mm"),
    wavelength(ALL, "max_wavelength_mm"),
    // As the library (`control::check_sd_scale`): 0 collapses the distribution.
    open_below(ALL, "sd_scale", "", 0.0, crate::control::SD_SCALE_MAX),
    closed(ALL, "compliance", "", 0.0, 1.0),
    amplitude(ALL, "initial_amplitude_um"),
    amplitude(ALL, "limit_amplitude_um"),
    seed(ALL, "seed"),
    // Eq. (4)-(5) accelerate over d: below 1 m the acceleration overflows.
    closed(ALL, "approach_distance_m", "m", 1.0, 1e4),
    closed(ALL, "stopping_fraction", "", 0.0, 1.0),
    closed(ALL, "stopping_speed_kmh", "km/h", 0.0, SPEED_MAX_KMH),
    closed(ALL, "express_speed_kmh", "km/h", 0.0, SPEED_MAX_KMH),
    closed(ALL, "station_sd_kmh", "km/h", 1e-6, 500.0),
    // 0: a checkpoint at every check (the tests use it).
    closed(ALL, "checkpoint_every_s", "s", 0.0, 1e6),
    // Hidden test option: stop as if interrupted after this many passes.
    closed(ALL, "stop_after", "", 0.0, 1e12),
    // growth, compliance
    closed(&["growth"], "points", "", 2.0, 1e5),
    closed(&["compliance"], "steps", "", 2.0, 1e4),
    // creep: Kalker's and FASTSIM's data cover these contacts.
    // Lower ends: a subnormal load or semi-axis divides into inf (fx / (μ Fn)).
    closed(&["creep"], "fn_n", "N", 1.0, 1e7),
    closed(&["creep"], "a_mm", "mm", 1e-3, 100.0),
    closed(&["creep"], "b_mm", "mm", 1e-3, 100.0),
    closed(&["creep"], "xi", "", -1.0, 1.0),
    closed(&["creep"], "eta", "", -1.0, 1.0),
    closed(&["creep"], "phi_per_m", "1/m", -1e3, 1e3),
    closed(&["creep"], "mu", "", 1e-3, 2.0),
    closed(&["creep"], "g_pa", "Pa", 1e6, 1e13),
    closed(&["creep"], "nu", "", 0.0, 0.5),
    closed(&["creep"], "speed_m_s", "m/s", 1e-3, 300.0),
    closed(&["creep"], "grid", "", 2.0, 2000.0),
    // simulate-2d
    closed(&["simulate-2d"], "passes", "", 1.0, 1e12),
    closed(&["simulate-2d"], "accel", "", 1.0, 1e9),
    closed(&["simulate-2d"], "snapshot_every", "", 1.0, 1e12),
    open_below(&["simulate-2d"], "static_load_kn", "kN", 0.0, 1e4),
    open_below(&["simulate-2d"], "static_deflection_um", "µm", 0.0, 1e4),
    closed(&["simulate-2d"], "creep_coefficient", "", 0.0, 10.0),
    wavelength(&["simulate-2d"], "band_min_mm"),
    wavelength(&["simulate-2d"], "band_max_mm"),
    closed(&["simulate-2d"], "checkpoint_every_passes", "", 1.0, 1e12),
    // simulate-3d: the time step as the site key `model_3d.time_step_s` allows.
    closed(&["simulate-3d"], "sets", "", 1.0, 1e5),
    closed(&["simulate-3d"], "passes", "", 2.0, 1e8),
    open_below(&["simulate-3d"], "accel", "", 0.0, 1e9),
    closed(&["simulate-3d"], "dt_s", "s", 1e-7, 1e-4),
    // A factor below 1e-6 leaves no wear to read (its proportional step overflows).
    closed(&["simulate-3d"], "wear_calibration", "", 1e-6, 1e6),
    seed(&["simulate-3d"], "broadband"),
    // generate-profile: up to 10 km of track; a sampling interval of a trolley or
    // finer (the standard spectra reach 0.8 mm).
    open_below(&["generate-profile"], "length_m", "m", 0.0, 1e4),
    closed(&["generate-profile"], "spacing_mm", "mm", 1e-2, 100.0),
    // wheel-rail: one wheelset position on a standard-range track (gauges 1000–1700
    // mm), shifts and angles of a curving wheelset, a wheel load up to 1 MN, and the
    // contact data of steel (as `creep`).
    closed(&["wheel-rail"], "lateral_shift_mm", "mm", -100.0, 100.0),
    closed(&["wheel-rail"], "yaw_rad", "rad", -0.2, 0.2),
    closed(&["wheel-rail"], "roll_rad", "rad", -0.2, 0.2),
    open_below(&["wheel-rail"], "vertical_load_n", "N", 0.0, 1e6),
    closed(
        &["wheel-rail", "simulate-3d"],
        "gauge_mm",
        "mm",
        1000.0,
        1700.0,
    ),
    closed(
        &["wheel-rail", "simulate-3d"],
        "gauge_height_mm",
        "mm",
        0.0,
        50.0,
    ),
    closed(
        &["wheel-rail", "simulate-3d"],
        "flange_back_mm",
        "mm",
        900.0,
        1700.0,
    ),
    closed(
        &["wheel-rail", "simulate-3d"],
        "flange_back_offset_mm",
        "mm",
        0.0,
        200.0,
    ),
    closed(&["wheel-rail"], "nominal_radius_mm", "mm", 100.0, 1000.0),
    closed(
        &["wheel-rail", "simulate-3d"],
        "rail_inclination",
        "",
        -0.2,
        0.2,
    ),
    closed(&["wheel-rail"], "friction", "", 1e-3, 2.0),
    closed(&["wheel-rail"], "speed_mm_s", "mm/s", 1.0, 3e5),
    closed(&["wheel-rail"], "pitch_rate_rad_s", "rad/s", -1e4, 1e4),
    closed(&["wheel-rail"], "shear_modulus_pa", "Pa", 1e6, 1e13),
    closed(&["wheel-rail"], "poisson_ratio", "", 0.0, 0.5),
    closed(&["wheel-rail"], "grid", "", 2.0, 2000.0),
    // field, speeds
    amplitude(&["field"], "limit_um"),
    wavelength(&["field"], "band_pass_short_mm"),
    wavelength(&["field"], "band_pass_long_mm"),
    open_below(&["speeds"], "bin_kmh", "km/h", 0.0, 100.0),
    seed(&["generate-examples"], "profile_seed"),
    seed(&["generate-examples"], "speed_seed"),
    // fit-receptance: the fit's own limit of modes.
    closed(&["fit-receptance"], "modes", "", 1.0, 20.0),
    // wavelength: an unsprung mass per wheel of a rail vehicle, a contact stiffness
    // about Hertz's 1e9 N/m, a creepage of a curving wheel (saturation near 0.01).
    closed(&["wavelength"], "unsprung_mass_kg", "kg", 10.0, 1e4),
    closed(
        &["wavelength"],
        "contact_stiffness_n_per_m",
        "N/m",
        1e7,
        1e11,
    ),
    closed(&["wavelength"], "lateral_creepage", "", -0.1, 0.1),
    open_below(&["wavelength"], "friction", "", 0.0, 2.0),
    // tune: a damping ratio and the relative sd of its prior (0 would be a prior
    // of infinite weight).
    open_below(&["tune"], "damping_ratio", "", 0.0, 1.0),
    open_below(&["tune"], "damping_ratio_rel_sd", "", 0.0, 10.0),
    // screen
    closed(&["screen"], "grind_cost_per_m", "per m", 0.0, 1e12),
    // The speed grid of a physical site: finer than 0.1 km/h adds nodes, not
    // accuracy; coarser than 20 km/h misses a distribution of sd 4.6 km/h.
    closed(&["screen"], "node_step_kmh", "km/h", 0.1, 20.0),
    // generate-network
    closed(&["generate-network"], "sites", "", 1.0, 1e6),
    closed(&["generate-network"], "physical_fraction", "", 0.0, 1.0),
    // design
    closed(&["design"], "classes", "", 1.0, 8.0),
    open_below(&["design"], "line_speed_kmh", "km/h", 0.0, SPEED_MAX_KMH),
    open_below(&["design"], "min_speed_kmh", "km/h", 0.0, SPEED_MAX_KMH),
    open_below(&["design"], "site_length_m", "m", 0.0, 1e5),
    closed(&["design"], "journey_time_budget_s", "s", 0.0, 1e5),
    closed(&["design"], "max_traction_increase", "", 0.0, 100.0),
    open_below(&["design"], "driver_sd_kmh", "km/h", 0.0, 100.0),
    closed(&["design"], "starts", "", 1.0, 64.0),
    closed(&["design"], "pareto_points", "", 0.0, 50.0),
    // Each budget is one more optimisation (about 0.1 s each).
    list(closed(&["design"], "budgets_s", "s", 0.0, 1e5), 50),
    // plan
    // A measured rate of a growing corrugation (plan needs the limit reached).
    open_below(&["plan"], "growth_rate", "per pass", 0.0, GROWTH_RATE_MAX),
    list(
        closed(
            &["plan"],
            "growth_rate_ci95",
            "per pass",
            -GROWTH_RATE_MAX,
            GROWTH_RATE_MAX,
        ),
        2,
    ),
    // A site file's traffic is limited to 1e9 passes a year.
    open_below(&["plan"], "passes_per_year", "", 0.0, 1e9),
    closed(&["plan"], "cost_per_grind", "", 0.0, 1e12),
    open_below(&["plan"], "horizon_years", "years", 0.0, 100.0),
    closed(&["plan"], "tuning_rel_sd", "", 0.0, 1.0),
    closed(&["plan"], "samples", "", 100.0, 1e7),
];

#[cfg(test)]
mod tests {
    /// `sd_scale`: the guard of the command line and the library (its own check and
    /// the spread it scales) accept and refuse the same values, 0 and the subnormals
    /// included.
    #[test]
    fn sd_scale_agrees_with_the_library() {
        let site = crate::site::Site::case_study();
        let d = site.speed().unwrap();
        let values = [
            0.0,
            -0.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            5e-324,
            1e-12,
            1.0,
            2.0,
            10.0,
            10.5,
            1e308,
        ];
        for cmd in ["control", "growth", "simulate-3d", "design"] {
            let b = crate::guard::bound(cmd, "sd_scale").unwrap();
            for v in values {
                let guard = b.check_all(&[v]).is_ok();
                let library = crate::control::check_sd_scale("sd_scale", v)
                    .and_then(|_| crate::control::spread_scaled(d, v))
                    .is_ok();
                assert_eq!(guard, library, "{cmd} --sd-scale {v}");
            }
        }
    }
}
