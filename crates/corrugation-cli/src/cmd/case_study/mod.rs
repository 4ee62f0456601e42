//! `case-study`: the whole paper on the embedded site, each quantity beside the
//! paper's value. Each part of the paper contributes its rows and figures from a
//! module of its own.

mod analytic;
mod field;
mod sim2d;
mod sim3d;
mod tuning;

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
}

pub fn run(args: Args) -> Result<()> {
    let ctx = Context {
        site: Site::case_study(),
        figures: args.out.clone(),
    };
    if let Some(dir) = &args.out {
        corrugation::io::create_dir(dir)?;
    }
    let mut rows = Vec::new();
    rows.extend(field::rows(&ctx)?);
    rows.extend(analytic::rows(&ctx)?);
    rows.extend(sim2d::rows(&ctx)?);
    rows.extend(sim3d::rows(&ctx)?);
    rows.extend(tuning::rows(&ctx)?);
    if let Some(dir) = &args.out {
        write_text(&dir.join("case_study.csv"), &csv(&rows))?;
        write_text(
            &dir.join("case_study.json"),
            &serde_json::to_string_pretty(&json(&rows))?,
        )?;
        write_text(&dir.join("report.html"), &html(&ctx.site.name, &rows, dir)?)?;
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

/// A self-contained HTML page: the table and every SVG figure in `dir`.
fn html(site: &str, rows: &[Row], dir: &std::path::Path) -> Result<String> {
    let esc = |t: &str| {
        t.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let mut s = format!(
        "<!doctype html><meta charset=\"utf-8\"><title>corrugation case study</title>\n\
         <style>body{{font-family:sans-serif;max-width:1000px;margin:auto}}td,th{{padding:2px 8px;border-bottom:1px solid #ddd}}td.n{{text-align:right}}</style>\n\
         <h1>Case study: {}</h1>\n<table><tr><th>quantity</th><th>unit</th><th>this tool</th><th>paper</th><th>difference</th><th>note</th></tr>\n",
        esc(site)
    );
    for r in rows {
        s.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td>{}</td></tr>\n",
            esc(&r.quantity),
            esc(&r.unit),
            sci(r.this_tool),
            r.paper.map(sci).unwrap_or_else(|| "-".into()),
            r.relative_difference().map(|d| format!("{:+.1} %", 100.0 * d)).unwrap_or_else(|| "-".into()),
            esc(&r.note)
        ));
    }
    s.push_str("</table>\n<h2>Figures</h2>\n");
    let mut figures: Vec<String> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".svg") && !n.starts_with('.'))
        .collect();
    figures.sort();
    for f in figures {
        s.push_str(&format!(
            "<h3>{}</h3><img src=\"{}\" width=\"960\">\n",
            esc(&f),
            esc(&f)
        ));
    }
    Ok(s)
}
