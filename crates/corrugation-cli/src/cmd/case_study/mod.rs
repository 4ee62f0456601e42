//! `case-study`: the whole paper on the embedded site, each quantity beside the
//! paper's value. Each part of the paper contributes its rows and figures from a
//! module of its own.

mod analytic;
mod field;
mod sim3d;

use crate::common::{print_json, print_table, sci, write_text, OutputArg};
use anyhow::Result;
use corrugation::site::Site;
use serde::Serialize;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Write the table (CSV, JSON) and the figures to this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArg,
}

/// One line of the comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub quantity: String,
    pub this_tool: f64,
    pub paper: Option<f64>,
    pub unit: String,
    /// Where the paper's value comes from, or why the two differ.
    pub note: String,
}

impl Row {
    pub fn new(quantity: &str, this_tool: f64, paper: Option<f64>, unit: &str, note: &str) -> Self {
        Row {
            quantity: quantity.into(),
            this_tool,
            paper,
            unit: unit.into(),
            note: note.into(),
        }
    }

    /// (this tool − paper) / paper.
    pub fn relative_difference(&self) -> Option<f64> {
        self.paper
            .filter(|p| *p != 0.0)
            .map(|p| self.this_tool / p - 1.0)
    }
}

/// What every section gets.
pub struct Context {
    pub site: Site,
    /// Directory for figures, if any.
    pub figures: Option<PathBuf>,
    #[allow(dead_code)] // for the simulation sections
    pub quiet: bool,
}

pub fn run(args: Args) -> Result<()> {
    let ctx = Context {
        site: Site::case_study(),
        figures: args.out.clone(),
        quiet: args.output.quiet || args.output.json,
    };
    if let Some(dir) = &args.out {
        corrugation::io::create_dir(dir)?;
    }
    let mut rows = Vec::new();
    rows.extend(field::rows(&ctx)?);
    rows.extend(analytic::rows(&ctx)?);
    rows.extend(sim3d::rows(&ctx)?);
    if let Some(dir) = &args.out {
        write_text(&dir.join("case_study.csv"), &csv(&rows))?;
        write_text(
            &dir.join("case_study.json"),
            &serde_json::to_string_pretty(&json(&rows))?,
        )?;
    }
    if args.output.json {
        return print_json(&json(&rows));
    }
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                format!("{} ({})", r.quantity, r.unit),
                sci(r.this_tool),
                r.paper.map(sci).unwrap_or_else(|| "-".into()),
                r.relative_difference()
                    .map(|d| format!("{:+.1} %", 100.0 * d))
                    .unwrap_or_else(|| "-".into()),
            ]
        })
        .collect();
    println!("Case study: {}", ctx.site.name);
    print_table(&["quantity", "this tool", "paper", "difference"], &table);
    println!();
    for r in &rows {
        println!("- {}: {}", r.quantity, r.note);
    }
    Ok(())
}

fn json(rows: &[Row]) -> serde_json::Value {
    serde_json::json!({ "rows": rows })
}

fn csv(rows: &[Row]) -> String {
    let mut s = String::from("quantity,unit,this_tool,paper,note\n");
    for r in rows {
        let q = |t: &str| format!("\"{}\"", t.replace('"', "\"\""));
        s.push_str(&format!(
            "{},{},{:e},{},{}\n",
            q(&r.quantity),
            q(&r.unit),
            r.this_tool,
            r.paper.map(|p| format!("{p:e}")).unwrap_or_default(),
            q(&r.note)
        ));
    }
    s
}
