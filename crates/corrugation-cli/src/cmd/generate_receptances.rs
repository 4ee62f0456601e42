//! `generate-receptances --out DIR`: writes the synthetic example receptances of the
//! case-study site (Appendix B modes with 1 % seeded noise,
//! `corrugation::dynamics::synthetic::example_files`). `--out examples/receptance`
//! regenerates the committed files.

use crate::common::write_files;
use anyhow::Result;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Directory to write the files to.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    corrugation::io::create_dir(&args.out)?;
    write_files(
        &args.out,
        &corrugation::dynamics::synthetic::example_files()?,
    )
}
