//! The JSON objects of the commands (DESIGN.md: keys are a contract, extended,
//! never renamed) are built by each model's module from its typed results; this
//! module holds what they share: the keys that may be absent and the guard that
//! keeps a NaN or an infinity from being printed as `null`.

#[cfg(test)]
use serde_json::json;
use serde_json::Value;

/// Keys whose value is legitimately absent (`null`) in some runs: optional results
/// (no traffic given, no confidence interval with two measurements, no analytic
/// reference for a replayed log, no sd of an unidentified parameter). Everywhere else
/// serde_json's `null` stands for a NaN or an infinity, which a command must reject or
/// compute, never print.
pub const OPTIONAL_KEYS: &[&str] = &[
    "annual_rate",
    // `field` with a site file without `[traffic]`: no annual rate, no years.
    "annual_rate_fft",
    "years_to_limit_fft",
    "ci95",
    "growth_rate_fft_ci95",
    "growth_rate_third_octave_ci95",
    // `field` on a band-level campaign: no CI from two measurements, no site traffic.
    "growth_rate_ci95",
    "passes_per_year",
    "analytic_growth_rate",
    "analytic_growth_at_dominant_wavelength",
    "years_to_limit",
    "passes_to_limit",
    "annual_factor",
    "log_slope_se",
    "sd",
    // `simulate-3d`: no CI from one set; no transverse profiles given.
    "growth_rate_ci95",
    "contact_geometry",
    // `simulate-3d --compare` / calibration: no CI from one set, or a ratio whose
    // denominator is not significantly non-zero (Fieller's interval unbounded).
    "growth_rate_sd_ci95",
    "growth_rate_2sd_ci95",
    "proportional_ci95",
    "ci95",
    // `case-study`: a quantity the paper does not state.
    "paper",
    // `tune`: the sd of a parameter the field data do not identify.
    "kb_sd",
    "kc_sd",
    "natural_frequency_rad_s_sd",
    "damping_ratio_sd",
    // `screen`: no campaign for the site; Gr ≤ 0 (the limit is never reached, so no
    // interval, time or factor); no price per metre given.
    "field_growth_rate",
    "grind_interval_years",
    "time_to_limit_years",
    "grind_interval_factor",
    "annual_cost",
    // `design`: a limit not set; `plan`: an unbounded quantile (draws without
    // growth), a field rate known only by its 95 % interval (normal, no dof).
    "journey_time_budget_s",
    "max_traction_increase",
    "p05",
    "p25",
    "p50",
    "p75",
    "p95",
    "dof",
    // `wavelength`: measured or single-position rail sets (no bay interpolation);
    // `simulate-3d` steady state: no traffic given, an unloaded wheel, λ = 0.
    "bay_interpolation",
    "bay_positions",
    "wheelset_passes_per_year",
    "wear_mm_per_year",
    "rail_wear_mm_per_year",
    "lateral_share",
    "pure_rolling_shift_m",
];

/// Path (`a.b[2].c`) of the first `null` outside [`OPTIONAL_KEYS`].
pub fn first_null(value: &Value, path: &str) -> Option<String> {
    match value {
        Value::Null => Some(if path.is_empty() {
            "(value)".into()
        } else {
            path.into()
        }),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, v)| first_null(v, &format!("{path}[{i}]"))),
        Value::Object(map) => map.iter().find_map(|(k, v)| {
            let key = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            if v.is_null() && OPTIONAL_KEYS.contains(&k.as_str()) {
                None
            } else {
                first_null(v, &key)
            }
        }),
        _ => None,
    }
}

/// `value` with every `-0` number written as `0` (a power of `-0.0` W reads as
/// a sign where there is none).
pub fn without_negative_zeros(value: &Value) -> Value {
    match value {
        Value::Number(n) if n.as_f64() == Some(0.0) && n.is_f64() => serde_json::json!(0.0),
        Value::Array(items) => Value::Array(items.iter().map(without_negative_zeros).collect()),
        Value::Object(map) => Value::Object(
            map.iter()
                .map(|(k, v)| (k.clone(), without_negative_zeros(v)))
                .collect(),
        ),
        other => other.clone(),
    }
}

/// `value` as pretty JSON, unless it holds a `null` where a number belongs; `-0`
/// is written `0`.
pub fn checked_json(value: &Value) -> crate::Result<String> {
    if let Some(path) = first_null(value, "") {
        return Err(crate::Error::Request(format!(
            "internal error: `{path}` is not a finite number (NaN or infinite); \
             refusing to print it as JSON null. Please report the command and its inputs."
        )));
    }
    serde_json::to_string_pretty(&without_negative_zeros(value))
        .map_err(|e| crate::Error::Request(e.to_string()))
}

#[cfg(test)]
mod null_guard_tests {
    use super::*;

    #[test]
    fn non_finite_numbers_never_reach_json() {
        // serde_json turns NaN and ±inf into null: the guard finds it by its path.
        let v = json!({"a": 1.0, "b": [1.0, f64::NAN], "c": {"d": f64::INFINITY}});
        assert_eq!(first_null(&v, "").as_deref(), Some("b[1]"));
        assert!(checked_json(&v).is_err());
        let v = json!({"c": {"d": f64::INFINITY}});
        assert_eq!(first_null(&v, "").as_deref(), Some("c.d"));
        // Optional results may be absent.
        let v = json!({"growth_rate": 1e-6, "annual_rate": null, "ci95": null});
        assert_eq!(first_null(&v, ""), None);
    }

    #[test]
    fn negative_zero_is_written_as_zero() {
        let v = json!({"p": -0.0, "q": [-0.0, -1.5], "n": 3});
        let text = checked_json(&v).unwrap();
        assert!(!text.contains("-0.0") && text.contains("-1.5"), "{text}");
        let back: Value = serde_json::from_str(&text).unwrap();
        assert!(back["p"].as_f64().unwrap().is_sign_positive());
        assert_eq!(back["n"], 3);
    }
}
