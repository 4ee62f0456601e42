//! `fit-receptance FILE --modes N`: modal fit of a measured receptance (Section 4.2,
//! Fig. 8, 9) by Levenberg–Marquardt; `--plot STEM` writes measured vs fitted
//! magnitude (STEM_magnitude.svg/.png) and phase (STEM_phase.svg/.png).

use crate::common::{print_json, print_table, sci, OutputArg};
use anyhow::{Context, Result};
use corrugation::dynamics::MeasuredReceptance;
use corrugation::fit::{fit_receptance, ReceptanceFit};
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Receptance CSV `frequency_hz,real_m_per_n,imag_m_per_n`.
    pub file: PathBuf,
    /// Number of single-degree-of-freedom modes to fit.
    #[arg(long, default_value_t = 5, value_parser = crate::common::count_usize::<1, 1_000>)]
    pub modes: usize,
    /// Write the figures STEM_magnitude and STEM_phase (.svg and .png).
    #[arg(long, value_name = "STEM")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArg,
}

pub fn run(args: Args) -> Result<()> {
    let data = corrugation::io::read_receptance(&args.file)
        .with_context(|| format!("cannot read receptance {}", args.file.display()))?;
    let fit = fit_receptance(&data, args.modes)
        .with_context(|| format!("cannot fit {} modes to {}", args.modes, args.file.display()))?;
    if let Some(stem) = &args.plot {
        let title = args
            .file
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        write_figures(&data, &fit, &title, stem)?;
    }
    if args.output.json {
        return print_json(&fit_json(&fit));
    }
    println!(
        "{}: {} points, {} modes, RMS relative residual {:.4} ({})",
        args.file.display(),
        fit.points,
        fit.modes.len(),
        fit.rms_relative_residual,
        fit.termination
    );
    let rows: Vec<Vec<String>> = fit
        .modes
        .iter()
        .map(|m| {
            vec![
                sci(m.natural_frequency_hz),
                sci(m.damping_ratio),
                sci(m.term.mass_kg),
                sci(m.term.stiffness_n_per_m),
                sci(m.term.damping_ns_per_m),
                format!("{:.2} %", 100.0 * m.natural_frequency_rel_sd),
                format!("{:.1} %", 100.0 * m.damping_ratio_rel_sd),
                if m.identified {
                    "yes".into()
                } else {
                    "no".into()
                },
            ]
        })
        .collect();
    print_table(
        &[
            "f_n (Hz)",
            "zeta",
            "m (kg)",
            "k (N/m)",
            "c (Ns/m)",
            "sd f_n",
            "sd zeta",
            "identified",
        ],
        &rows,
    );
    Ok(())
}

/// The JSON of a fit: `modes: [{mass_kg, stiffness_n_per_m, damping_ns_per_m, …}]`.
pub fn fit_json(fit: &ReceptanceFit) -> serde_json::Value {
    corrugation::output::fit_json(fit)
}

/// Fig. 8/9 style: measured and fitted |R| (log–log) and phase.
pub fn write_figures(
    data: &MeasuredReceptance,
    fit: &ReceptanceFit,
    title: &str,
    stem: &Path,
) -> Result<()> {
    for (suffix, chart) in corrugation::report::receptance_fit_charts(data, fit, title) {
        chart
            .write(&with_suffix(stem, suffix))
            .with_context(|| format!("cannot write{} figure", suffix.replace('_', " ")))?;
    }
    Ok(())
}

pub use corrugation::report::with_suffix;
