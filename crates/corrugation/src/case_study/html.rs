//! `report.html`: the case study as one page, ordered like the paper (field →
//! analytic → 2D → 3D → control) with the comparison table first, every figure with
//! its caption. The figures are SVG files beside the page (`NAME.svg`); the page
//! loads nothing else (no scripts, fonts or styles from elsewhere) and reflows to a
//! phone's width.

use super::{CaseStudy, Row, Section};

/// 5 significant digits, trailing zeros dropped (`25874`, `8.6348e-6`): the shared
/// formatter of the tables.
fn number(v: f64) -> String {
    crate::format::sig(v, 5)
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "\
*{box-sizing:border-box}\
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,sans-serif;line-height:1.45;margin:0 auto;padding:0 1rem 3rem;max-width:68rem;color:#1a1a1a;background:#fff}\
h1{font-size:1.6rem;margin:1.2rem 0 .4rem}h2{font-size:1.25rem;margin:2rem 0 .6rem;border-bottom:2px solid #ccd}\
nav{display:flex;flex-wrap:wrap;gap:.2rem 1rem}nav a{white-space:nowrap}\
.scroll{overflow-x:auto;-webkit-overflow-scrolling:touch}\
table{border-collapse:collapse;font-size:.9rem;min-width:40rem}\
td,th{padding:.25rem .5rem;border-bottom:1px solid #ddd;vertical-align:top;text-align:left}\
td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\
tr.sec th{background:#eef;font-size:.95rem}\
td.note{font-size:.8rem;color:#444;min-width:16rem}\
figure{margin:1.2rem 0;padding:0}\
figure img{display:block;width:100%;height:auto;border:1px solid #eee}\
figcaption{font-size:.9rem;color:#333;margin-top:.3rem}\
.warn{background:#fff4d6;border-left:4px solid #e0a800;padding:.4rem .8rem}";

fn difference(r: &Row) -> String {
    r.relative_difference()
        .map(|d| format!("{:+.1} %", 100.0 * d))
        .unwrap_or_else(|| "-".into())
}

fn anchor(s: Section) -> &'static str {
    match s {
        Section::Field => "field",
        Section::Analytic => "analytic",
        Section::TwoD => "model-2d",
        Section::ThreeD => "model-3d",
        Section::Control => "control",
    }
}

/// The page; figure `NAME` is referenced as `NAME.svg` beside it.
pub fn report_html(cs: &CaseStudy) -> String {
    let mut s = format!(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>Case study: {}</title><style>{STYLE}</style></head><body>\n\
         <h1>Case study: {}</h1>\n<p>Every quantity of the paper's case study computed by this tool beside the paper's value, \
         ordered like the paper. Field data and receptances are the repository's synthetic examples; see each note.</p>\n<nav>",
        escape(&cs.site_name),
        escape(&cs.site_name)
    );
    s.push_str("<a href=\"#comparison\">Comparison</a>");
    for sec in Section::ALL {
        s.push_str(&format!(
            "<a href=\"#{}\">{}</a>",
            anchor(sec),
            escape(sec.title().split(" (").next().unwrap_or(""))
        ));
    }
    s.push_str("</nav>\n");
    for w in &cs.warnings {
        s.push_str(&format!("<p class=\"warn\">Warning: {}</p>\n", escape(w)));
    }
    s.push_str(
        "<h2 id=\"comparison\">Comparison with the paper</h2>\n<div class=\"scroll\"><table>\
         <tr><th>quantity</th><th>unit</th><th>this tool</th><th>paper</th><th>difference</th><th>note</th></tr>\n",
    );
    for sec in Section::ALL {
        let rows: Vec<&Row> = cs.rows.iter().filter(|r| r.section == sec).collect();
        if rows.is_empty() {
            continue;
        }
        s.push_str(&format!(
            "<tr class=\"sec\"><th colspan=\"6\"><a href=\"#{}\">{}</a></th></tr>\n",
            anchor(sec),
            escape(sec.title())
        ));
        for r in rows {
            s.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"note\">{}</td></tr>\n",
                escape(&r.quantity),
                escape(&r.unit),
                number(r.this_tool),
                r.paper.map(number).unwrap_or_else(|| "-".into()),
                difference(r),
                escape(&r.note)
            ));
        }
    }
    s.push_str("</table></div>\n");
    let mut n = 0;
    for sec in Section::ALL {
        s.push_str(&format!(
            "<h2 id=\"{}\">{}</h2>\n",
            anchor(sec),
            escape(sec.title())
        ));
        let figures: Vec<_> = cs.figures.iter().filter(|f| f.section == sec).collect();
        if figures.is_empty() {
            s.push_str("<p>No figure; the rows of this section are in the comparison table.</p>\n");
        }
        for f in figures {
            n += 1;
            s.push_str(&format!(
                "<figure id=\"{name}\"><img src=\"{name}.svg\" alt=\"{title}\" width=\"960\" height=\"640\">\
                 <figcaption><b>Figure {n}.</b> {caption} <small>({name})</small></figcaption></figure>\n",
                name = escape(&f.name),
                title = escape(&f.chart.title),
                caption = escape(&f.caption),
            ));
        }
    }
    s.push_str("</body></html>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case_study::{Figure, Row, Section};
    use crate::plot::Chart;

    fn study() -> CaseStudy {
        let row = |q: &str, s| Row::new(q, 1.0, Some(2.0), "m", "a <note> & more").in_section(s);
        let fig = |n: &str, s| {
            Figure::new(
                n,
                s,
                format!("caption of {n}: Gr = 8.6e-6"),
                Chart::default(),
            )
        };
        CaseStudy {
            site_name: "site".into(),
            // Deliberately not in the paper's order.
            rows: vec![
                row("control row", Section::Control),
                row("field row", Section::Field),
            ],
            figures: vec![
                fig("fig15", Section::Control),
                fig("fig2", Section::Field),
                fig("fig7a", Section::TwoD),
            ],
            warnings: vec!["grid cut short".into()],
        }
    }

    #[test]
    fn table_first_then_sections_in_the_paper_order() {
        let h = report_html(&study());
        let at = |s: &str| h.find(s).unwrap_or_else(|| panic!("{s} missing"));
        assert!(at("id=\"comparison\"") < at("id=\"field\""));
        // The table lists its rows by section: field before control.
        assert!(at("field row") < at("control row"));
        for (a, b) in [
            ("field", "analytic"),
            ("analytic", "model-2d"),
            ("model-2d", "model-3d"),
            ("model-3d", "control"),
        ] {
            assert!(
                at(&format!("<h2 id=\"{a}\"")) < at(&format!("<h2 id=\"{b}\"")),
                "{a} before {b}"
            );
        }
        assert!(at("src=\"fig2.svg\"") < at("src=\"fig7a.svg\""));
        assert!(at("src=\"fig7a.svg\"") < at("src=\"fig15.svg\""));
    }

    #[test]
    fn every_figure_has_its_caption_and_text_is_escaped() {
        let h = report_html(&study());
        for n in ["fig15", "fig2", "fig7a"] {
            assert!(h.contains(&format!("caption of {n}: Gr = 8.6e-6")), "{n}");
        }
        assert!(h.contains("a &lt;note&gt; &amp; more") && !h.contains("<note>"));
        assert!(h.contains("grid cut short"));
        // Readable on a phone: the viewport is the device's, images scale to it.
        assert!(h.contains("width=device-width") && h.contains("img{display:block;width:100%"));
    }

    #[test]
    fn the_page_loads_nothing_from_elsewhere() {
        let h = report_html(&study());
        assert!(!h.contains("http://") && !h.contains("https://") && !h.contains("<script"));
    }
}
