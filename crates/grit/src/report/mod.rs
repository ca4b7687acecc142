//! Reports of wear runs: the figures and tables an engineer looks at, written next to the run
//! file, made from plain data ([`CaseData`]) so they do not depend on how the run was made.
//!
//! Per case ([`report_case`]):
//! - `<case>_wear_map.svg`: the body seen from the jet (orthographic, painter's algorithm),
//!   coloured by smoothed wear depth, one panel per model, with a colour bar; grey hatching where
//!   the relative statistical uncertainty is above the case's limit ([`fields`] says how it is
//!   estimated);
//! - `<case>_series.svg`: step size and interaction counts over time;
//! - `<case>_histograms.svg`: impact angle and speed histograms;
//! - `<case>_summary.md` / `.csv`: per model, the removed mass, the peak depth and where it sits,
//!   the force on the body, the share of the jet's grains that hit it; and the pattern
//!   correlation between the models ([`patterns`]), and the statistical-uncertainty statement
//!   for the triangles carrying most of each model's wear ([`uncertainty`]).
//!
//! Over several cases on one mesh (jet angles, [`report_study`]): `<study>_study.md/.csv` and
//! `<study>_study_patterns.csv` with the correlation between angles for each model (named apart
//! from the cases' `<case>_summary.md`, so a study named like one of its cases overwrites nothing).
//!
//! From a run: [`CaseRecorder`] observes a `grit_couple::world::World` step by step and turns
//! it into a [`CaseData`] at the end.
//!
//! SVG is drawn with plotters' SVG backend, built without font support: text is written as
//! `<text>` elements and no font file is read.
//!
//! ```
//! use glam::DVec3;
//! use grit::report::{CaseData, MeshData, ModelWear, report_case};
//!
//! // One square of two triangles facing the jet (the jet travels along +x).
//! let mesh = MeshData {
//!     vertices: vec![DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.0, 0.0, 1e-3),
//!                    DVec3::new(0.0, 1e-3, 1e-3), DVec3::new(0.0, 1e-3, 0.0)],
//!     triangles: vec![[0, 1, 2], [0, 2, 3]],
//! };
//! let case = CaseData {
//!     case: "doc".into(), angle_deg: 0.0, view_direction: DVec3::X, view_up: DVec3::Y,
//!     mesh, wall_density: 7900.0,
//!     models: vec![ModelWear { label: "finnie".into(), volume: vec![2e-15, 1e-15] }],
//!     impacts: vec![200, 100], smoothing_length: 0.0, max_relative_uncertainty: 0.3,
//!     series: vec![], histogram: None, body_force: DVec3::new(1.0, 0.0, 0.0),
//!     grains_emitted: 400.0, grains_hit: 300.0,
//! };
//! let dir = std::env::temp_dir().join(format!("grit-report-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let report = report_case(&case, &dir).unwrap();
//! let row = &report.summary.rows[0];
//! assert!((row.removed_mass - 3e-15 * 7900.0).abs() < 1e-24);
//! assert_eq!(row.peak_triangle, 0); // 2e-15 m^3 on 0.5 mm^2
//! assert!((report.summary.hit_share - 0.75).abs() < 1e-12);
//! assert!(dir.join("doc_wear_map.svg").exists());
//! # std::fs::remove_dir_all(&dir).ok();
//! ```

pub mod bucket_zones;
pub mod colour;
pub mod correlation;
mod error;
pub mod fields;
pub mod histogram_plot;
mod input;
pub mod patterns;
pub mod projection;
pub mod recorder;
pub mod resolution;
pub mod series_plot;
pub mod summary;
pub mod svg;
pub mod time_windows;
pub mod uncertainty;
pub mod wear_map;

use std::path::{Path, PathBuf};

pub use error::ReportError;
pub use fields::{MapFields, default_smoothing_length, map_fields};
pub use input::{CaseData, MeshData, ModelWear, SeriesPoint};
pub use patterns::{PairCorrelation, angle_correlations, model_correlations};
pub use recorder::{CaseRecorder, RecorderState};
pub use summary::{CaseSummary, ModelRow, summarise};

/// What [`report_case`] computed and wrote.
#[derive(Clone, Debug)]
pub struct CaseReport {
    /// The summary table rows.
    pub summary: CaseSummary,
    /// The smoothed map fields.
    pub fields: MapFields,
    /// Pattern correlation between every pair of models.
    pub model_pairs: Vec<PairCorrelation>,
    /// The statistical-uncertainty statement per model ([`uncertainty`]).
    pub uncertainty: Vec<uncertainty::ModelUncertainty>,
    /// The files written.
    pub files: Vec<PathBuf>,
    /// The markdown text of the case's report (also in `<case>_summary.md`).
    pub markdown: String,
}

/// Computes and writes the report of one case into `dir` (see the module doc for the files).
pub fn report_case(case: &CaseData, dir: &Path) -> Result<CaseReport, ReportError> {
    let fields = map_fields(case)?;
    let summary = summarise(case, &fields);
    let model_pairs = model_correlations(&case.case, &fields);
    let uncertainty = uncertainty::model_uncertainty(case, &fields);
    let mut files = Vec::new();
    let path = |suffix: &str| dir.join(format!("{}_{suffix}", case.case));

    let p = path("wear_map.svg");
    wear_map::write_wear_map(&p, case, &fields)?;
    files.push(p);
    let p = path("series.svg");
    series_plot::write_series(&p, &case.case, &case.series)?;
    files.push(p);
    if let Some(h) = &case.histogram {
        let p = path("histograms.svg");
        histogram_plot::write_histograms(&p, &case.case, h)?;
        files.push(p);
    }
    let markdown = format!(
        "# Wear report: {}\n\nJet angle {:+.0} deg; {} simulated impacts; maps smoothed over L = {:.3e} m; \
         relative uncertainty 1/sqrt(N_eff), hatched above {:.0} %.\n\n## Summary\n\n{}\n## Statistical uncertainty\n\n{}\n## Patterns between models\n\n{}",
        case.case,
        case.angle_deg,
        summary.impacts,
        case.smoothing_length,
        100.0 * case.max_relative_uncertainty,
        summary::summary_markdown(std::slice::from_ref(&summary)),
        uncertainty::uncertainty_markdown(case, &uncertainty),
        patterns::patterns_markdown(&model_pairs)
    );
    let p = path("summary.md");
    svg::write_text(&p, &markdown)?;
    files.push(p);
    let p = path("summary.csv");
    svg::write_text(&p, &summary::summary_csv(std::slice::from_ref(&summary)))?;
    files.push(p);
    let p = path("patterns.csv");
    svg::write_text(&p, &patterns::patterns_csv(&model_pairs))?;
    files.push(p);
    Ok(CaseReport {
        summary,
        fields,
        model_pairs,
        uncertainty,
        files,
        markdown,
    })
}

/// What [`report_study`] computed and wrote.
#[derive(Clone, Debug)]
pub struct StudyReport {
    /// Correlation between the cases (angles) for each model.
    pub angle_pairs: Vec<PairCorrelation>,
    /// The files written.
    pub files: Vec<PathBuf>,
    /// The markdown text (also in `<study>_study.md`).
    pub markdown: String,
}

/// Writes the combined summary and the between-case (between-angle) pattern comparison of
/// several case reports on one mesh into `dir` as `<study>_study.md/.csv` and
/// `<study>_study_patterns.csv` (a study may share its name with one of its cases: the case's
/// `<case>_summary.md` is kept).
pub fn report_study(
    study: &str,
    reports: &[CaseReport],
    dir: &Path,
) -> Result<StudyReport, ReportError> {
    let named: Vec<(String, &MapFields)> = reports
        .iter()
        .map(|r| (r.summary.case.clone(), &r.fields))
        .collect();
    let angle_pairs = angle_correlations(&named)?;
    let summaries: Vec<CaseSummary> = reports.iter().map(|r| r.summary.clone()).collect();
    let model_pairs: Vec<PairCorrelation> = reports
        .iter()
        .flat_map(|r| r.model_pairs.iter().cloned())
        .collect();
    let markdown = format!(
        "# Wear study: {study}\n\n## Summary\n\n{}\n## Patterns between models (per angle)\n\n{}\n## Patterns between angles (per model)\n\n{}",
        summary::summary_markdown(&summaries),
        patterns::patterns_markdown(&model_pairs),
        patterns::patterns_markdown(&angle_pairs)
    );
    let mut files = Vec::new();
    let p = dir.join(format!("{study}_study.md"));
    svg::write_text(&p, &markdown)?;
    files.push(p);
    let p = dir.join(format!("{study}_study.csv"));
    svg::write_text(&p, &summary::summary_csv(&summaries))?;
    files.push(p);
    let mut all = model_pairs;
    all.extend(angle_pairs.iter().cloned());
    let p = dir.join(format!("{study}_study_patterns.csv"));
    svg::write_text(&p, &patterns::patterns_csv(&all))?;
    files.push(p);
    Ok(StudyReport {
        angle_pairs,
        files,
        markdown,
    })
}
