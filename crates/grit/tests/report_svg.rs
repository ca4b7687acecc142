//! The report's files on synthetic data: SVG files are written and well-formed (every tag
//! closed in order), the wear map colours the worn triangle and hatches the uncertain one, the
//! summary and pattern tables hold the numbers computed from the inputs.

use std::path::PathBuf;

use glam::DVec3;
use grit::report::svg::hatch_segments;
use grit::report::{CaseData, MeshData, ModelWear, SeriesPoint, report_case, report_study};
use grit_wear::{AngleSpeedHistogram, HistogramSpec};

/// Checks that `text` is one well-formed XML element tree (tags balanced and nested); returns
/// the root element's name and the number of elements.
fn check_xml(text: &str) -> Result<(String, usize), String> {
    let mut stack: Vec<String> = Vec::new();
    let mut root = None;
    let mut elements = 0;
    let mut rest = text;
    while let Some(start) = rest.find('<') {
        let end = rest[start..].find('>').ok_or("unterminated tag")? + start;
        let tag = &rest[start + 1..end];
        rest = &rest[end + 1..];
        if tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack
                .pop()
                .ok_or(format!("</{name}> without opening tag"))?;
            if open != name.trim() {
                return Err(format!("<{open}> closed by </{name}>"));
            }
            continue;
        }
        let name: String = tag
            .split(|c: char| c.is_whitespace() || c == '/')
            .next()
            .unwrap_or("")
            .to_string();
        if name.is_empty() {
            return Err(format!("empty tag <{tag}>"));
        }
        elements += 1;
        if stack.is_empty() {
            if root.is_some() {
                return Err("two root elements".into());
            }
            root = Some(name.clone());
        }
        if !tag.ends_with('/') {
            stack.push(name);
        }
    }
    if !stack.is_empty() {
        return Err(format!("unclosed tags {stack:?}"));
    }
    if rest.contains('>') {
        return Err("stray '>' after the last tag".into());
    }
    Ok((root.ok_or("no element")?, elements))
}

#[test]
fn the_xml_checker_rejects_broken_files() {
    assert!(check_xml("<svg><g></g></svg>").is_ok());
    assert!(check_xml("<svg><g></svg>").is_err());
    assert!(check_xml("<svg></svg><svg></svg>").is_err());
    assert!(check_xml("<svg><rect/>").is_err());
}

/// Two triangles facing the jet (+x): triangle 0 well sampled, triangle 1 hit 4 times only.
/// Behind them (x = 1 mm) a back-facing triangle that must not be drawn.
fn case(dir_name: &str, angle: f64) -> (CaseData, PathBuf) {
    let mm = 1e-3;
    let mesh = MeshData {
        vertices: vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, 4.0 * mm),
            DVec3::new(0.0, 4.0 * mm, 4.0 * mm),
            DVec3::new(0.0, 4.0 * mm, 0.0),
            DVec3::new(mm, 0.0, 0.0),
            DVec3::new(mm, 4.0 * mm, 4.0 * mm),
            DVec3::new(mm, 0.0, 4.0 * mm),
        ],
        // Normals: (0,0,4)x(0,4,4) = (-16, 0, 0): facing -x, towards the jet. The back one
        // (4, 5, 6) has normal +x.
        triangles: vec![[0, 1, 2], [0, 2, 3], [4, 5, 6]],
    };
    let mut h = AngleSpeedHistogram::new(HistogramSpec::default()).unwrap();
    for k in 0..50 {
        h.add(20.0 + k as f64 * 0.2, (10.0 + k as f64).to_radians(), 1.0);
    }
    let series = (1..=20)
        .map(|k| SeriesPoint {
            time: k as f64 * 1e-5,
            dt: 1e-5 * (1.0 + 0.01 * k as f64),
            fluid_interactions: 1000 + 10 * k,
            fluid_grain_interactions: 30,
            grain_contacts: 0,
            grain_wall_contacts: k % 3,
            fluid_count: 500,
            grain_count: 5,
        })
        .collect();
    let data = CaseData {
        case: dir_name.into(),
        angle_deg: angle,
        view_direction: DVec3::X,
        view_up: DVec3::Y,
        mesh,
        wall_density: 7900.0,
        models: vec![
            ModelWear {
                label: "finnie".into(),
                volume: vec![4e-15, 1e-16, 0.0],
            },
            ModelWear {
                label: "bitter".into(),
                volume: vec![1e-15, 2e-15, 0.0],
            },
        ],
        impacts: vec![400, 4, 0],
        smoothing_length: 0.0,
        max_relative_uncertainty: 0.3,
        series,
        histogram: Some(h),
        body_force: DVec3::new(2.5, 0.0, 0.1),
        grains_emitted: 1000.0,
        grains_hit: 250.0,
    };
    let dir = std::env::temp_dir().join(format!("grit-report-{dir_name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    (data, dir)
}

#[test]
fn svg_files_are_written_and_well_formed() {
    let (data, dir) = case("svg", 0.0);
    let report = report_case(&data, &dir).unwrap();
    let svgs: Vec<_> = report
        .files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    assert_eq!(svgs.len(), 3, "{:?}", report.files);
    for p in svgs {
        let text = std::fs::read_to_string(p).unwrap();
        let (root, n) = check_xml(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert_eq!(root, "svg", "{}", p.display());
        assert!(n > 10, "{}: only {n} elements", p.display());
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn wear_map_draws_front_faces_colours_and_hatching() {
    let (data, dir) = case("map", 0.0);
    let fields = grit::report::map_fields(&data).unwrap();
    let text = grit::report::wear_map::wear_map_svg(&data, &fields).unwrap();
    // Two models x two front triangles; the back face is culled.
    assert_eq!(
        text.matches("<polygon").count(),
        4,
        "back face drawn or front missing"
    );
    // Triangle 1 rests on 4 impacts: 1/sqrt(4) = 0.5 > 0.3, hatched in HATCH grey.
    assert!((fields.relative_uncertainty[1] - 0.5).abs() < 1e-12);
    assert!((fields.relative_uncertainty[0] - 0.05).abs() < 1e-12);
    assert!(text.contains("#6E6E6E"), "no hatching drawn");
    // The peak of each panel has the top colour of viridis (253, 231, 37) = #FDE725.
    assert!(
        text.matches("#FDE725").count() >= 2,
        "peaks not in the top colour"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn summary_and_patterns_hold_the_input_numbers() {
    let (data, dir) = case("sum", 0.0);
    let r = report_case(&data, &dir).unwrap();
    let f = &r.summary.rows[0];
    assert_eq!(f.label, "finnie");
    assert!((f.removed_volume - 4.1e-15).abs() < 1e-27);
    assert!((f.removed_mass - 4.1e-15 * 7900.0).abs() < 1e-22);
    // Peak on triangle 0: 4e-15 m^3 over its 8 mm^2.
    assert_eq!(f.peak_triangle, 0);
    assert!((f.peak_depth - 4e-15 / 8e-6).abs() < 1e-22);
    assert!((r.summary.hit_share - 0.25).abs() < 1e-15);
    assert_eq!(r.summary.impacts, 404);
    // Finnie and Bitter disagree in ranking on the two worn triangles: r = -1 on two points.
    assert_eq!(r.model_pairs.len(), 1);
    assert!((r.model_pairs[0].pearson.unwrap() + 1.0).abs() < 1e-12);
    let csv = std::fs::read_to_string(dir.join("sum_summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3);
    assert!(csv.lines().nth(1).unwrap().starts_with("sum,0,finnie,"));

    // Study over two "angles" on the same mesh: identical fields correlate to 1.
    let (mut other, dir2) = case("sum2", 20.0);
    other.case = "sum_p20".into();
    let r2 = report_case(&other, &dir2).unwrap();
    let study = report_study("study", &[r, r2.clone()], &dir).unwrap();
    assert_eq!(study.angle_pairs.len(), 2);
    for p in &study.angle_pairs {
        assert!((p.pearson.unwrap() - 1.0).abs() < 1e-12);
    }
    assert!(dir.join("study_study.md").exists());
    // A study named like one of its cases leaves that case's summary in place (it once
    // overwrote `pelton_quick_summary.md` with the study's).
    let name = r2.summary.case.clone();
    let before = std::fs::read_to_string(dir2.join(format!("{name}_summary.md"))).unwrap();
    report_study(&name, std::slice::from_ref(&r2), &dir2).unwrap();
    let after = std::fs::read_to_string(dir2.join(format!("{name}_summary.md"))).unwrap();
    assert_eq!(before, after);
    assert!(dir2.join(format!("{name}_study.md")).exists());
    std::fs::remove_dir_all(&dir).ok();
    std::fs::remove_dir_all(&dir2).ok();
}

#[test]
fn bad_inputs_are_errors_naming_the_field() {
    let (mut data, dir) = case("bad", 0.0);
    data.models[1].volume.pop();
    let e = report_case(&data, &dir).unwrap_err().to_string();
    assert!(e.contains("models[1].volume"), "{e}");
    let (mut data, _) = case("bad", 0.0);
    data.mesh.triangles[2][1] = 99;
    let e = report_case(&data, &dir).unwrap_err().to_string();
    assert!(e.contains("mesh.triangles[2]"), "{e}");
    let (mut data, _) = case("bad", 0.0);
    data.models[0].volume[0] = f64::NAN;
    let e = report_case(&data, &dir).unwrap_err().to_string();
    assert!(e.contains("models[0].volume[0]"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn hatch_segments_stay_inside_the_triangle() {
    let p = [(0.0, 0.0), (40.0, 0.0), (0.0, 30.0)];
    let segs = hatch_segments(p, 5.0);
    assert!(!segs.is_empty());
    for s in &segs {
        for &(x, y) in s {
            // Inside the triangle x >= 0, y >= 0, x/40 + y/30 <= 1 (with rounding slack).
            assert!(
                x >= -1e-9 && y >= -1e-9 && x / 40.0 + y / 30.0 <= 1.0 + 1e-9,
                "({x}, {y})"
            );
        }
        // On one hatch line x - y = k * 5.
        let c0 = s[0].0 - s[0].1;
        let c1 = s[1].0 - s[1].1;
        assert!((c0 - c1).abs() < 1e-9 && (c0 / 5.0 - (c0 / 5.0).round()).abs() < 1e-9);
    }
}
