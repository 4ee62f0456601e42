//! The case study: the whole paper on the embedded site, each quantity beside the
//! paper's value, with its figures as data. Each part of the paper contributes its
//! rows and figures from a module of its own; [`run`] reports its stages and the
//! progress of the long ones to an [`Observer`], which may also cancel it.

mod analytic;
mod field;
pub mod html;
mod sim2d;
mod sim3d;
pub mod text;
mod tuning;

use crate::error::{Error, Result};
use crate::plot::Chart;
use crate::site::Site;
use serde::Serialize;

/// The part of the paper a row or figure belongs to, in the paper's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Section {
    /// Section 3: field measurements, the speed log.
    Field,
    /// Sections 4, Appendix A, B: the analytic (Eq. 23) model, its receptances and tuning.
    Analytic,
    /// Sections 4.1, 5: the 2D time-domain model.
    TwoD,
    /// Sections 4.2, 5: the 3D bogie model.
    ThreeD,
    /// Sections 5, 6: speed control, grind interval, compliance, traction.
    Control,
}

impl Section {
    pub const ALL: [Section; 5] = [
        Section::Field,
        Section::Analytic,
        Section::TwoD,
        Section::ThreeD,
        Section::Control,
    ];

    /// Heading of the section in the report.
    pub fn title(self) -> &'static str {
        match self {
            Section::Field => "Field measurements (Section 3)",
            Section::Analytic => {
                "Analytic model, receptances and tuning (Sections 4, Appendices A, B)"
            }
            Section::TwoD => "2D time-domain model (Sections 4.1, 5)",
            Section::ThreeD => "3D bogie model (Sections 4.2, 5)",
            Section::Control => "Speed control (Sections 5, 6)",
        }
    }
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
    pub section: Section,
}

impl Row {
    pub fn new(quantity: &str, this_tool: f64, paper: Option<f64>, unit: &str, note: &str) -> Self {
        Row {
            quantity: quantity.into(),
            this_tool,
            paper,
            unit: unit.into(),
            note: note.into(),
            section: Section::Analytic,
        }
    }

    /// The row, in `section`.
    pub fn in_section(mut self, section: Section) -> Self {
        self.section = section;
        self
    }

    /// (this tool − paper) / paper.
    pub fn relative_difference(&self) -> Option<f64> {
        self.paper
            .filter(|p| *p != 0.0)
            .map(|p| self.this_tool / p - 1.0)
    }
}

/// A figure as data: its file stem, section, caption (with the numbers it shows) and chart.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File stem, e.g. `fig15_compliance` (the CLI writes `.svg` and `.png`).
    pub name: String,
    pub section: Section,
    pub caption: String,
    pub chart: Chart,
}

impl Figure {
    pub fn new(
        name: impl Into<String>,
        section: Section,
        caption: impl Into<String>,
        chart: Chart,
    ) -> Self {
        Figure {
            name: name.into(),
            section,
            caption: caption.into(),
            chart,
        }
    }
}

/// The case study's result.
#[derive(Debug, Clone)]
pub struct CaseStudy {
    pub site_name: String,
    /// In the order the stages ran (field, analytic, 2D, 3D, tuning).
    pub rows: Vec<Row>,
    pub figures: Vec<Figure>,
    /// Conditions the reader should know of (e.g. a speed grid cut short).
    pub warnings: Vec<String>,
}

/// Stages, progress and cancellation of [`run`] (shared with other long runs).
pub use crate::observe::{Observer, Silent, Stage};

/// What every section gets.
pub(crate) struct Context<'a> {
    pub site: Site,
    pub observer: &'a dyn Observer,
}

impl Context<'_> {
    /// `Err(Cancelled)` if the observer asks to stop.
    pub fn check(&self) -> Result<()> {
        if self.observer.cancelled() {
            Err(Error::Cancelled)
        } else {
            Ok(())
        }
    }
}

/// The stages of [`run`], in order.
pub const STAGES: [&str; 5] = [
    "field campaign and speed log (Section 3)",
    "analytic model and control (Sections 5, 6)",
    "2D time-domain runs (9 months and 3 years, at sd and 2 x sd)",
    "3D bogie model: 5 Monte Carlo runs at the site's calibration, small-amplitude and speed-averaged growth",
    "receptance fits, dominant wavelength, tuning (Section 4, Appendices A, B)",
];

/// Runs the case study on the embedded site.
pub fn run(observer: &dyn Observer) -> Result<CaseStudy> {
    let ctx = Context {
        site: Site::case_study(),
        observer,
    };
    let mut out = CaseStudy {
        site_name: ctx.site.name.clone(),
        rows: Vec::new(),
        figures: Vec::new(),
        warnings: Vec::new(),
    };
    type SectionFn = fn(&Context, &mut CaseStudy) -> Result<()>;
    let sections: [SectionFn; 5] = [
        field::run,
        analytic::run,
        sim2d::run,
        sim3d::run,
        tuning::run,
    ];
    for (i, section) in sections.iter().enumerate() {
        ctx.check()?;
        observer.stage(Stage {
            index: i + 1,
            total: STAGES.len(),
            name: STAGES[i],
        });
        section(&ctx, &mut out)?;
    }
    Ok(out)
}

impl CaseStudy {
    /// Writes the figures (SVG, PNG), `case_study.csv`, `case_study.json` and
    /// `report.html` into `dir`, each file whole; the error names the file.
    pub fn write(&self, dir: &std::path::Path) -> Result<()> {
        for f in &self.figures {
            crate::plot::write_chart(&f.chart, &dir.join(&f.name))?;
        }
        let json = serde_json::to_string_pretty(&json(&self.rows))
            .map_err(|e| Error::Request(e.to_string()))?;
        crate::io::write_file(&dir.join("case_study.csv"), &csv(&self.rows))?;
        crate::io::write_file(&dir.join("case_study.json"), &json)?;
        crate::io::write_file(&dir.join("report.html"), &html::report_html(self))
    }
}

/// The rows as the `case_study.json` object.
pub fn json(rows: &[Row]) -> serde_json::Value {
    serde_json::json!({ "rows": rows })
}

/// The rows as `case_study.csv`.
pub fn csv(rows: &[Row]) -> String {
    let mut s = String::from("quantity,unit,this_tool,paper,note\n");
    for r in rows {
        let q = |t: &str| crate::io::csv_text(t);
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn a_table_row_that_is_not_finite_is_not_written() {
        let rows = [
            Row::new("Gr", 8.6e-6, Some(8.0e-6), "1/pass", "fine"),
            Row::new("ratio", f64::NAN, None, "-", "broken"),
        ];
        let dir = std::env::temp_dir().join(format!("corr-cs-nan-{}", std::process::id()));
        let path = dir.join("case_study.csv");
        let e = crate::io::write_file(&path, &csv(&rows))
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3") && e.contains("`this_tool`"), "{e}");
        assert!(!path.exists());
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// Records the stages and cancels once `stop_at` has been announced.
    struct Recorder {
        stages: Mutex<Vec<Stage>>,
        stop_at: usize,
    }

    impl Observer for Recorder {
        fn stage(&self, stage: Stage) {
            self.stages.lock().unwrap().push(stage);
        }
        fn cancelled(&self) -> bool {
            self.stages
                .lock()
                .unwrap()
                .last()
                .is_some_and(|s| s.index >= self.stop_at)
        }
    }

    #[test]
    fn stages_are_announced_in_order_and_a_cancel_stops_the_run() {
        let r = Recorder {
            stages: Mutex::new(Vec::new()),
            stop_at: 1,
        };
        // Stage 1 (field, about a second) runs; the check before stage 2 sees the cancel.
        match run(&r) {
            Err(Error::Cancelled) => {}
            other => panic!("expected Cancelled, got {:?}", other.map(|c| c.rows.len())),
        }
        let stages = r.stages.lock().unwrap();
        assert_eq!(stages[0].index, 1);
        assert_eq!(stages[0].total, STAGES.len());
        assert_eq!(stages[0].name, STAGES[0]);
        assert_eq!(stages.len(), 1, "no stage after the cancel");
    }

    #[test]
    fn relative_difference_is_against_the_paper() {
        let r = Row::new("x", 1.1, Some(1.0), "-", "");
        assert!((r.relative_difference().unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(
            Row::new("x", 1.0, Some(0.0), "-", "").relative_difference(),
            None
        );
        assert_eq!(
            Row::new("x", 1.0, None, "-", "").relative_difference(),
            None
        );
    }
}
