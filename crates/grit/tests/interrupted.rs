//! A run killed mid-way (SIGKILL, no chance to clean up) leaves a file that opens and holds every
//! snapshot flushed before the kill, and its last complete checkpoint.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use grit::output::FileSummary;

#[test]
fn a_killed_run_leaves_a_readable_file() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("grit-interrupted");
    std::fs::create_dir_all(&dir).unwrap();
    let h5 = dir.join("killed.h5");
    let xdmf = h5.with_extension("xdmf");
    let _ = std::fs::remove_file(&xdmf);
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/cases/jet_plate.ron");
    let mut child = Command::new(env!("CARGO_BIN_EXE_grit"))
        .arg("run")
        .arg(&scene)
        .args(["--quiet", "--end-time", "1.0", "--out"])
        .arg(&h5)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // The sidecar is rewritten after each snapshot is flushed: wait for the third one.
    let start = Instant::now();
    let snapshots = || {
        std::fs::read_to_string(&xdmf)
            .map(|t| t.matches("CollectionType=\"Spatial\"").count())
            .unwrap_or(0)
    };
    while snapshots() < 3 {
        if let Ok(Some(status)) = child.try_wait() {
            panic!("grit ended before it was killed: {status}");
        }
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no third snapshot after 300 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let summary = FileSummary::read(&h5).expect("the killed run's file opens");
    assert!(summary.snapshots.len() >= 3, "{:?}", summary.snapshots);
    for (k, s) in summary.snapshots.iter().enumerate() {
        assert_eq!(s.index, k);
        assert!((s.time - k as f64 * 1e-3).abs() < 1e-12, "{s:?}");
    }
    assert!(summary.series_rows > 0);
    // The last complete checkpoint stays readable (a checkpoint being written at the kill has
    // no `complete` mark and is ignored).
    let last = summary
        .checkpoints
        .iter()
        .rev()
        .find(|c| c.complete)
        .expect("a complete checkpoint");
    let file = hdf5::File::open(&h5).unwrap();
    let cp = grit::output::checkpoint::read(&file, &h5, last.snapshot).unwrap();
    assert_eq!(cp.time().unwrap().to_bits(), last.time.to_bits());
    assert!(!cp.columns.u64("fluid/id", None).unwrap().is_empty());
}
