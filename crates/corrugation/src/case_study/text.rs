//! The printed case study: each quantity beside the paper's value, then the notes.

use super::CaseStudy;
use crate::report::text::{sci, sci_or_dash, Text};

/// The table and the notes of a case study.
pub fn text(cs: &CaseStudy) -> Text {
    let rows: Vec<Vec<String>> = cs
        .rows
        .iter()
        .map(|r| {
            vec![
                format!("{} ({})", r.quantity, r.unit),
                sci(r.this_tool),
                sci_or_dash(r.paper),
                r.relative_difference()
                    .map(|d| format!("{:+.1} %", 100.0 * d))
                    .unwrap_or_else(|| "-".into()),
            ]
        })
        .collect();
    let mut t = Text::new();
    t.line(format!("Case study: {}", cs.site_name));
    t.table(&["quantity", "this tool", "paper", "difference"], &rows);
    t.line("");
    for r in &cs.rows {
        t.line(format!("- {}: {}", r.quantity, r.note));
    }
    t
}
