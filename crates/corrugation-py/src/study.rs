//! The case study (`corrugation::case_study`) with its stages and progress reported
//! to an optional Python callable.

use crate::convert::{interruptible, json_text};
use corrugation::case_study::{html::report_html, Observer, Stage};
use corrugation::plot::Style;
use pyo3::prelude::*;
use serde_json::json;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Forwards stages and progress to `callback(event: dict)` (with the GIL, from the
/// thread that reports them) and cancels when the waiting thread saw Ctrl-C or the
/// callback raised.
struct PyObserver<'a> {
    callback: Option<Py<PyAny>>,
    stop: &'a AtomicBool,
    /// Percent of the current stage last reported (callbacks at most once a percent).
    last_percent: AtomicU64,
    stage: AtomicU64,
}

impl PyObserver<'_> {
    fn send(&self, event: serde_json::Value) {
        let Some(cb) = &self.callback else { return };
        Python::attach(|py| {
            let result = (|| -> PyResult<()> {
                let json = py.import("json")?;
                let d = json.call_method1("loads", (event.to_string(),))?;
                cb.call1(py, (d,))?;
                Ok(())
            })();
            if let Err(e) = result {
                e.print(py);
                self.stop.store(true, Ordering::SeqCst);
            }
        });
    }
}

impl Observer for PyObserver<'_> {
    fn stage(&self, stage: Stage) {
        self.stage.store(stage.index as u64, Ordering::Relaxed);
        self.last_percent.store(0, Ordering::Relaxed);
        self.send(json!({"stage": stage.index, "stages": stage.total, "name": stage.name}));
    }

    fn progress(&self, done: u64, total: u64) {
        if total == 0 || self.callback.is_none() {
            return;
        }
        let percent = 100 * done / total;
        if self.last_percent.fetch_max(percent, Ordering::Relaxed) < percent {
            self.send(json!({
                "stage": self.stage.load(Ordering::Relaxed),
                "done": done,
                "total": total,
            }));
        }
    }

    fn cancelled(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// Runs the case study (a few minutes of CPU). `progress(event)` is called with
/// `{"stage", "stages", "name"}` before each stage and `{"stage", "done", "total"}`
/// as simulated passes complete. With `out_dir`, writes what `case-study --out`
/// writes (figures as SVG and PNG, case_study.csv/json, report.html).
#[pyfunction]
#[pyo3(signature = (out_dir = None, progress = None))]
pub fn case_study(
    py: Python<'_>,
    out_dir: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let cs = interruptible(py, |stop| {
        let observer = PyObserver {
            callback: progress,
            stop,
            last_percent: AtomicU64::new(0),
            stage: AtomicU64::new(0),
        };
        let cs = corrugation::case_study::run(&observer)?;
        if let Some(dir) = &out_dir {
            corrugation::io::create_dir(dir)?;
            for f in &cs.figures {
                f.chart.write(&dir.join(&f.name))?;
            }
            let text = |s: String| s.into_bytes();
            corrugation::io::atomic_write(
                &dir.join("case_study.csv"),
                &text(corrugation::case_study::csv(&cs.rows)),
            )?;
            corrugation::io::atomic_write(
                &dir.join("case_study.json"),
                &text(
                    serde_json::to_string_pretty(&corrugation::case_study::json(&cs.rows))
                        .unwrap_or_default(),
                ),
            )?;
            corrugation::io::atomic_write(&dir.join("report.html"), &text(report_html(&cs)))?;
        }
        Ok(cs)
    })?;
    let figures: Vec<_> = cs
        .figures
        .iter()
        .map(|f| {
            json!({
                "name": f.name,
                "section": f.section,
                "caption": f.caption,
                "title": f.chart.title,
                "x_label": f.chart.x_label,
                "y_label": f.chart.y_label,
                "x_log": f.chart.x_log,
                "y_log": f.chart.y_log,
                "series": f.chart.series.iter().map(|s| json!({
                    "label": s.label,
                    "style": match s.style { Style::Line => "line", Style::Dashed => "dashed", Style::Points => "points" },
                    "x": s.points.iter().map(|p| p.0).collect::<Vec<_>>(),
                    "y": s.points.iter().map(|p| p.1).collect::<Vec<_>>(),
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    json_text(&json!({
        "site": cs.site_name,
        "rows": cs.rows,
        "figures": figures,
        "warnings": cs.warnings,
    }))
}
