//! `grit resume`: a run to T/2 resumed to T gives the file of the straight run to T, dataset for
//! dataset and bit for bit (the checkpoint holds the whole state; the reference is the straight
//! run, restart = continuation); a changed scene, another grit version and a finished run are
//! refused with what to do; the end-of-run report of the resumed run equals the straight run's
//! (it covers the whole run, not the resumed part); SIGINT stops a run with a snapshot and a checkpoint that `grit info`
//! lists and `grit resume` continues.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use grit::output::FileSummary;
use hdf5::types::VarLenUnicode;

/// A vertical water jet carrying 1 % quartz onto a steel plate; the emitter runs all along.
const SCENE: &str = r#"
Scene(
  name: "resume-jet", end_time: 0.004, gravity: (0, 0, -9.81),
  domain: (min: (-0.01, -0.01, -0.006), max: (0.01, 0.01, 0.01)),
  materials: {
    "water": Fluid(density: 1000.0, viscosity: 1.0e-3),
    "quartz": Solid(density: 2650, youngs_modulus: 9.4e10, poisson: 0.17),
    "steel": Solid(density: 7850, youngs_modulus: 2.0e11, poisson: 0.3, flow_stress: 4.16e8, hardness: 1.8e9),
  },
  fluid: Some((material: "water", spacing: 1.0e-3, kernel: WendlandC2, h_over_dx: 1.3,
               eos: Tait(gamma: 7.0, sound_speed: Auto(mach: 0.1)), viscosity: Artificial(alpha: 0.05),
               diffusion: DeltaSph(0.1))),
  grains: Some((material: "quartz", diameter: Uniform(min: 2.0e-4, max: 4.0e-4),
                contact: Hertz(restitution: 0.5))),
  coupling: (mode: OneWay),
  bodies: [ (name: "plate", mesh: Box(min: (-0.009, -0.009, -0.004), max: (0.009, 0.009, 0.0)),
             material: "steel", wear: [Finnie((k: 2.0, psi: 2.0))]) ],
  emitters: [ Jet((origin: (0, 0, 0.003), direction: (0, 0, -1), diameter: 0.006, speed: 4.0,
                   grain_volume_fraction: 0.01, parcel_weight: 1.0)) ],
  output: (every: 1.0e-3, file: "resume.h5"),
)
"#;

fn grit() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grit"))
}

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(c: &mut Command) -> String {
    let out = c.output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    text
}

fn fails(c: &mut Command) -> String {
    let out = c.output().unwrap();
    assert!(
        !out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Every dataset of a file with its raw bytes (f64, u64 and u32 datasets), sorted by path; the
/// per-step wall-clock column is left out (it is a timing).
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

/// The report files `<stem>_<suffix>` next to a run file, with the case name `stem` replaced
/// by `run`, sorted by suffix.
fn report_files(dir: &Path, stem: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            let suffix = name.strip_prefix(&format!("{stem}_"))?.to_string();
            let text = std::fs::read_to_string(dir.join(&name)).unwrap();
            Some((suffix, text.replace(stem, "run")))
        })
        .collect();
    out.sort();
    out
}

fn set_text_attr(location: &hdf5::Location, name: &str, text: &str) {
    location.delete_attr(name).unwrap();
    let v: VarLenUnicode = text.parse().unwrap();
    location
        .new_attr::<VarLenUnicode>()
        .create(name)
        .unwrap()
        .write_scalar(&v)
        .unwrap();
}

#[test]
fn run_to_half_then_resume_equals_the_straight_run_bit_for_bit() {
    let d = dir("grit-resume");
    let scene = d.join("resume.ron");
    std::fs::write(&scene, SCENE).unwrap();
    let straight = d.join("straight.h5");
    let split = d.join("split.h5");
    ok(grit()
        .arg("run")
        .arg(&scene)
        .args(["--quiet", "--out"])
        .arg(&straight));
    ok(grit()
        .arg("run")
        .arg(&scene)
        .args(["--quiet", "--end-time", "0.002", "--out"])
        .arg(&split));
    let info = ok(grit().arg("info").arg(&split));
    assert!(info.contains("checkpoints: 2 complete"), "{info}");
    assert!(info.contains("t = 2.000000e-3 s"), "{info}");
    let half_report = report_files(&d, "split");
    let text = ok(grit().arg("resume").arg(&split).arg("--quiet"));
    assert!(text.contains("particle-steps/s"), "{text}");
    // The end-of-run report (markdown, tables, maps, series and histogram plots) of the resumed
    // run covers the whole run: it equals the straight run's, up to the case name, and differs
    // from the report the first half wrote.
    let whole = report_files(&d, "straight");
    let resumed = report_files(&d, "split");
    assert_eq!(
        whole.len(),
        6,
        "report files: {:?}",
        whole.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for ((name, x), (_, y)) in whole.iter().zip(&resumed) {
        assert!(
            x == y,
            "report {name} of the resumed run differs from the straight run's:\n{x}\n---\n{y}"
        );
    }
    let md = |files: &[(String, String)]| {
        files
            .iter()
            .find(|f| f.0 == "summary.md")
            .map(|f| f.1.clone())
            .unwrap()
    };
    assert!(md(&whole).contains("Wear report: run"), "{}", md(&whole));
    assert_ne!(
        md(&half_report),
        md(&whole),
        "the half run's report equals the whole run's"
    );
    let a = contents(&straight);
    let b = contents(&split);
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b));
    assert!(
        a.iter()
            .any(|(n, _)| n.starts_with("/checkpoint/4/dem/pairs"))
    );
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(
            x == y,
            "{name} differs between the straight and the resumed run"
        );
    }
    // The ParaView sidecar too (up to the file name inside it).
    let xdmf = |p: &Path, name: &str| {
        std::fs::read_to_string(p.with_extension("xdmf"))
            .unwrap()
            .replace(name, "run.h5")
    };
    assert_eq!(
        xdmf(&straight, "straight.h5"),
        xdmf(&split, "split.h5"),
        "XDMF sidecars differ"
    );
    let s = FileSummary::read(&split).unwrap();
    assert_eq!(s.snapshots.len(), 5);
    assert_eq!(
        s.series_rows,
        FileSummary::read(&straight).unwrap().series_rows
    );

    // The run is complete: resuming needs a later end time, which is allowed.
    let e = fails(grit().arg("resume").arg(&split));
    assert!(
        e.contains("already reached") && e.contains("--end-time"),
        "{e}"
    );
    ok(grit()
        .arg("resume")
        .arg(&split)
        .args(["--quiet", "--end-time", "0.0045"]));
    let s = FileSummary::read(&split).unwrap();
    assert!((s.snapshots.last().unwrap().time - 0.0045).abs() < 1e-12);

    // A changed scene and another grit version are refused, saying what to do.
    {
        let f = hdf5::File::open_rw(&split).unwrap();
        let changed = SCENE.replace("gravity: (0, 0, -9.81)", "gravity: (0, 0, -9.8)");
        set_text_attr(&f, "scene", &changed);
    }
    let e = fails(
        grit()
            .arg("resume")
            .arg(&split)
            .args(["--end-time", "0.006"]),
    );
    assert!(
        e.contains("scene changed") && e.contains("start a new run"),
        "{e}"
    );
    {
        let f = hdf5::File::open_rw(&split).unwrap();
        set_text_attr(&f, "scene", SCENE);
        let last = FileSummary::read(&split)
            .unwrap()
            .checkpoints
            .last()
            .unwrap()
            .snapshot;
        let g = f.group(&format!("checkpoint/{last}")).unwrap();
        set_text_attr(&g, "version", "0.0.1-other");
    }
    let e = fails(
        grit()
            .arg("resume")
            .arg(&split)
            .args(["--end-time", "0.006"]),
    );
    assert!(e.contains("written by grit 0.0.1-other"), "{e}");
}

#[test]
fn sigint_stops_with_a_checkpoint_that_resume_continues() {
    let d = dir("grit-sigint");
    let h5 = d.join("sigint.h5");
    let xdmf = h5.with_extension("xdmf");
    let _ = std::fs::remove_file(&xdmf);
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/cases/jet_plate.ron");
    let mut child = grit()
        .arg("run")
        .arg(&scene)
        .args(["--quiet", "--end-time", "1.0", "--out"])
        .arg(&h5)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let snapshots = || {
        std::fs::read_to_string(&xdmf)
            .map(|t| t.matches("CollectionType=\"Spatial\"").count())
            .unwrap_or(0)
    };
    while snapshots() < 2 {
        if let Ok(Some(status)) = child.try_wait() {
            panic!("grit ended before the interrupt: {status}");
        }
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no second snapshot"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(
        err.contains("interrupted at") && err.contains("grit resume"),
        "{err}"
    );
    let s = FileSummary::read(&h5).unwrap();
    let last = s.checkpoints.last().unwrap().clone();
    assert!(last.complete);
    // The interrupt checkpoint comes with the last snapshot, at the time the run stopped.
    assert_eq!(last.snapshot + 1, s.snapshots.len());
    assert_eq!(
        last.time.to_bits(),
        s.snapshots.last().unwrap().time.to_bits()
    );
    let info = ok(grit().arg("info").arg(&h5));
    assert!(
        info.contains("checkpoints:") && info.contains("step"),
        "{info}"
    );
    let end = format!("{:e}", last.time + 5e-4);
    ok(grit()
        .arg("resume")
        .arg(&h5)
        .args(["--quiet", "--end-time", &end]));
    let s = FileSummary::read(&h5).unwrap();
    assert!((s.snapshots.last().unwrap().time - (last.time + 5e-4)).abs() < 1e-12);
}
