//! The paper's published values (`data/paper_case_study.toml`, embedded),
//! for the "paper" column of the case study. Nothing here feeds a model.

use std::sync::OnceLock;

/// The transcribed parameters and results of the paper.
pub const PAPER_CASE_STUDY_TOML: &str = include_str!("../data/paper_case_study.toml");

fn table() -> &'static toml::Table {
    static T: OnceLock<toml::Table> = OnceLock::new();
    T.get_or_init(|| {
        PAPER_CASE_STUDY_TOML
            .parse()
            .expect("embedded reference TOML is valid (tested)")
    })
}

/// A number of the paper by dotted key, e.g. `results.growth_rate_2x_sd`.
pub fn paper_value(key: &str) -> Option<f64> {
    let mut v: &toml::Value = table().get(key.split('.').next()?)?;
    for part in key.split('.').skip(1) {
        v = v.get(part)?;
    }
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

#[cfg(test)]
mod tests {
    #[test]
    fn reads_published_values() {
        assert_eq!(
            super::paper_value("results.growth_rate_2x_sd_analytic"),
            Some(5.2e-6)
        );
        assert_eq!(
            super::paper_value("field.bogie_passes_logged"),
            Some(25874.0)
        );
        assert_eq!(super::paper_value("results.nothing"), None);
    }
}
