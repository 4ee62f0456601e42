//! `corrugation`: rail corrugation growth prediction and speed-control study.
//! A thin layer over the library: parse arguments, load inputs, call models, print.

mod cmd;
mod common;

use clap::{Parser, Subcommand};

/// Wear-type rail corrugation growth under pass-speed distributions.
#[derive(Parser)]
#[command(name = "corrugation", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The whole case study of the paper on the embedded site, with the paper's values.
    CaseStudy(cmd::case_study::Args),
    /// Expected growth spectrum G(λ) and growth rate Gr (Eq. 2, 3, 23).
    Growth(cmd::growth::Args),
    /// Growth under a changed speed distribution; grind interval and cost saving.
    Control(cmd::control::Args),
    /// Growth rate versus driver compliance (Fig. 15).
    Compliance(cmd::compliance::Args),
    /// Traction side effect before the site (Eq. 4, 5).
    Traction(cmd::traction::Args),
    /// 3D bogie-curving model: growth rate, dominant wavelength, frictional power.
    #[command(name = "simulate-3d")]
    Simulate3d(cmd::simulate_3d::Args),
    /// Field campaign: spectra, dominant wavelength, field growth rate (Eq. 1).
    Field(cmd::field::Args),
    /// Speed-log statistics, KDE and normal fit.
    Speeds(cmd::speeds::Args),
    /// Write the synthetic example data of the case-study site (seeded generator).
    GenerateExamples(cmd::generate_examples::Args),
    /// Contact forces of one wheel–rail contact (linear Kalker, SHE, Polach, FASTSIM).
    Creep(cmd::creep::Args),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::CaseStudy(a) => cmd::case_study::run(a),
        Command::Growth(a) => cmd::growth::run(a),
        Command::Control(a) => cmd::control::run(a),
        Command::Compliance(a) => cmd::compliance::run(a),
        Command::Traction(a) => cmd::traction::run(a),
        Command::Simulate3d(a) => cmd::simulate_3d::run(a),
        Command::Field(a) => cmd::field::run(a),
        Command::Speeds(a) => cmd::speeds::run(a),
        Command::GenerateExamples(a) => cmd::generate_examples::run(a),
        Command::Creep(a) => cmd::creep::run(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
