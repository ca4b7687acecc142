//! The `grit` binary end to end: mesh tools, scene checking with positioned errors, a short run
//! read back through the hdf5 crate, and identical file content with 1 and 2 threads.

use std::path::{Path, PathBuf};
use std::process::Command;

use grit::output::FileSummary;

fn grit() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grit"))
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn out_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("grit-cli-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn mesh_bucket_writes_a_mesh_that_mesh_check_accepts() {
    let stl = out_dir().join("bucket.stl");
    let status = grit()
        .args(["mesh", "bucket", "--jet-diameter", "0.01", "--out"])
        .arg(&stl)
        .status()
        .unwrap();
    assert!(status.success());
    let output = grit().args(["mesh", "check"]).arg(&stl).output().unwrap();
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{text}");
    assert!(text.contains("open edges            0"), "{text}");
    assert!(text.contains("boundary              usable"), "{text}");
}

#[test]
fn mesh_check_rejects_an_open_mesh() {
    // One triangle: three open edges, no volume.
    let stl = out_dir().join("open.stl");
    std::fs::write(
        &stl,
        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n",
    )
    .unwrap();
    let output = grit().args(["mesh", "check"]).arg(&stl).output().unwrap();
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(!output.status.success(), "{text}");
    assert!(text.contains("open edges            3"), "{text}");
}

#[test]
fn check_reports_syntax_errors_at_line_and_column_and_validation_problems_by_path() {
    let bad = out_dir().join("bad.ron");
    std::fs::write(&bad, "Scene(\n  name: \"x\",\n  bogus: 1)\n").unwrap();
    let output = grit().arg("check").arg(&bad).output().unwrap();
    assert!(!output.status.success());
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(err.contains("bad.ron:3:"), "{err}");
    assert!(err.contains("bogus"), "{err}");

    let scene = std::fs::read_to_string(workspace().join("data/cases/jet_plate.ron")).unwrap();
    let invalid = out_dir().join("invalid.ron");
    std::fs::write(&invalid, scene.replace("end_time: 0.006", "end_time: -1.0")).unwrap();
    let output = grit().arg("check").arg(&invalid).output().unwrap();
    assert!(!output.status.success());
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(err.contains("end_time"), "{err}");

    let output = grit()
        .arg("check")
        .arg(workspace().join("data/cases/jet_plate.ron"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{text}");
    assert!(text.contains("sound speed"), "{text}");
}

/// Every dataset of a file with its raw bytes (f64, u64 and u32 datasets, checkpoints included),
/// sorted by path.
fn contents(path: &Path) -> Vec<(String, Vec<u8>)> {
    use hdf5::types::{FloatSize, IntSize, TypeDescriptor};
    fn walk(g: &hdf5::Group, prefix: &str, out: &mut Vec<(String, Vec<u8>)>) {
        for name in g.member_names().unwrap() {
            let full = format!("{prefix}/{name}");
            if let Ok(sub) = g.group(&name) {
                walk(&sub, &full, out);
                continue;
            }
            let ds = g.dataset(&name).unwrap();
            // By stored type: HDF5 would convert integers to f64 (and u64 to u32) silently.
            let bytes = match ds.dtype().unwrap().to_descriptor().unwrap() {
                TypeDescriptor::Float(FloatSize::U8) => {
                    let v: Vec<f64> = ds.read_raw().unwrap();
                    v.iter().flat_map(|x| x.to_le_bytes()).collect()
                }
                TypeDescriptor::Unsigned(IntSize::U8) => {
                    let v: Vec<u64> = ds.read_raw().unwrap();
                    v.iter().flat_map(|x| x.to_le_bytes()).collect()
                }
                _ => {
                    let v: Vec<u32> = ds.read_raw().unwrap();
                    v.iter().flat_map(|x| x.to_le_bytes()).collect()
                }
            };
            out.push((full, bytes));
        }
    }
    let file = hdf5::File::open(path).unwrap();
    let mut out = Vec::new();
    walk(&file, "", &mut out);
    out.retain(|(name, _)| name != "/series/wall_seconds");
    out.sort();
    out
}

#[test]
fn a_short_run_reads_back_and_is_identical_with_one_and_two_threads() {
    let scene = workspace().join("data/cases/jet_plate.ron");
    let mut files = Vec::new();
    for threads in ["1", "2"] {
        let h5 = out_dir().join(format!("jet_plate_{threads}.h5"));
        let output = grit()
            .arg("run")
            .arg(&scene)
            .args([
                "--end-time",
                "0.0015",
                "--quiet",
                "--threads",
                threads,
                "--out",
            ])
            .arg(&h5)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&output.stdout);
        assert!(
            output.status.success(),
            "{text}\n{}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert!(text.contains("particle-steps/s"), "{text}");
        files.push(h5);
    }
    let summary = FileSummary::read(&files[0]).unwrap();
    assert_eq!(summary.scene_name, "jet-plate");
    assert!(summary.scene_text.contains("Jet((origin"));
    // Snapshots at t = 0, 1 ms, 1.5 ms; the jet has emitted fluid by then.
    let times: Vec<f64> = summary.snapshots.iter().map(|s| s.time).collect();
    assert_eq!(times.len(), 3, "{times:?}");
    assert!((times[2] - 0.0015).abs() < 1e-12, "{times:?}");
    assert!(summary.snapshots[2].fluid > summary.snapshots[1].fluid);
    assert!(summary.series_rows > 10);
    assert_eq!(summary.meshes[0].triangles, 12, "a box is 12 triangles");
    assert!(files[0].with_extension("xdmf").is_file());
    let (a, b) = (contents(&files[0]), contents(&files[1]));
    assert_eq!(a.len(), b.len());
    for ((na, va), (nb, vb)) in a.iter().zip(&b) {
        assert_eq!(na, nb);
        assert!(va == vb, "{na} differs between 1 and 2 threads");
    }
}
