//! `generate-examples --out DIR`: writes the synthetic example data of the case-study
//! site (profiles at 0, 3, 6, 9 months, campaign.toml, speeds.csv) with the seeded
//! generator `corrugation::field::synthetic`. `--out examples` regenerates the
//! committed files.

use crate::common::write_files;
use anyhow::Result;
use corrugation::field::synthetic::{SyntheticCampaign, SyntheticSpeedLog};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Directory to write the files to.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Seed of the profiles (default: the committed examples' seed).
    #[arg(long, value_parser = crate::common::count_u64::<0, { u64::MAX }>)]
    pub profile_seed: Option<u64>,
    /// Seed of the speed log (default: the committed examples' seed).
    #[arg(long, value_parser = crate::common::count_u64::<0, { u64::MAX }>)]
    pub speed_seed: Option<u64>,
}

pub fn run(args: Args) -> Result<()> {
    let mut campaign = SyntheticCampaign::default();
    let mut log = SyntheticSpeedLog::default();
    if let Some(s) = args.profile_seed {
        campaign.seed = s;
    }
    if let Some(s) = args.speed_seed {
        log.seed = s;
    }
    corrugation::io::create_dir(&args.out)?;
    let mut files = campaign.files()?;
    files.push(log.file()?);
    write_files(&args.out, &files)
}
