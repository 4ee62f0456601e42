//! `fit-receptance FILE --modes N`: modal fit of a measured receptance (Section 4.2,
//! Fig. 8, 9) by Levenberg–Marquardt; `--plot STEM` writes measured vs fitted
//! magnitude (STEM_magnitude.svg/.png) and phase (STEM_phase.svg/.png).

use crate::common::{print_json, print_table, sci, OutputArg};
use anyhow::{Context, Result};
use corrugation::dynamics::MeasuredReceptance;
use corrugation::fit::{fit_receptance, ReceptanceFit};
use corrugation::plot::{Chart, Series};
use serde_json::json;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Receptance CSV `frequency_hz,real_m_per_n,imag_m_per_n`.
    pub file: PathBuf,
    /// Number of single-degree-of-freedom modes to fit.
    #[arg(long, default_value_t = 5)]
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
    json!({
        "modes": fit.modes,
        "rms_relative_residual": fit.rms_relative_residual,
        "points": fit.points,
        "converged": fit.converged,
        "termination": fit.termination,
        "weighting": "relative: residual (R_fit - R)/|R|, real and imaginary parts",
    })
}

/// Fig. 8/9 style: measured and fitted |R| (log–log) and phase.
pub fn write_figures(
    data: &MeasuredReceptance,
    fit: &ReceptanceFit,
    title: &str,
    stem: &Path,
) -> Result<()> {
    let model = fit.receptance();
    let measured: Vec<(f64, num_complex_like::C)> = data
        .frequency_hz
        .iter()
        .zip(&data.receptance_m_per_n)
        .map(|(&f, r)| (f, (r.re, r.im)))
        .collect();
    let fitted: Vec<(f64, num_complex_like::C)> = data
        .frequency_hz
        .iter()
        .map(|&f| {
            let r = model.at_hz(f);
            (f, (r.re, r.im))
        })
        .collect();
    let mag = |v: &[(f64, num_complex_like::C)]| {
        v.iter().map(|(f, (re, im))| (*f, re.hypot(*im))).collect()
    };
    // Unwrapped: noise about ±180° must not draw full-height jumps.
    let phase = |v: &[(f64, num_complex_like::C)]| -> Vec<(f64, f64)> {
        let wrapped: Vec<f64> = v
            .iter()
            .map(|(_, (re, im))| im.atan2(*re).to_degrees())
            .collect();
        v.iter()
            .map(|(f, _)| *f)
            .zip(corrugation::plot::unwrap_degrees(&wrapped))
            .collect()
    };
    let label = format!("{}-mode fit", fit.modes.len());
    Chart {
        title: format!("Receptance magnitude: {title}"),
        x_label: "frequency (Hz)".into(),
        y_label: "|R| (m/N)".into(),
        series: vec![
            Series::line("measured", mag(&measured)),
            Series::dashed(&label, mag(&fitted)),
        ],
        x_log: true,
        y_log: true,
    }
    .write(&with_suffix(stem, "_magnitude"))
    .context("cannot write magnitude figure")?;
    Chart {
        title: format!("Receptance phase: {title}"),
        x_label: "frequency (Hz)".into(),
        y_label: "phase (degrees)".into(),
        series: vec![
            Series::line("measured", phase(&measured)),
            Series::dashed(label, phase(&fitted)),
        ],
        x_log: true,
        y_log: false,
    }
    .write(&with_suffix(stem, "_phase"))
    .context("cannot write phase figure")?;
    Ok(())
}

/// `dir/name` → `dir/name{suffix}`.
pub fn with_suffix(stem: &Path, suffix: &str) -> PathBuf {
    let name = stem
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    stem.with_file_name(format!("{name}{suffix}"))
}

mod num_complex_like {
    /// (real, imaginary) of a complex value.
    pub type C = (f64, f64);
}
