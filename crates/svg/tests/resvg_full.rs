//! The whole copied half of resvg's test suite (`tests/data/resvg-suite/tests/`, 888 tests):
//! each test is rendered at its reference PNG's width with the suite's fonts and with file
//! reads allowed under the suite's folder; both images are composited over white, and a
//! test *passes* when at most 1% of its pixels have a channel more than 8/255 off.
//!
//! The known failures are listed in `tests/resvg-known-failures.txt`, one `path: reason`
//! line per test (grouped under `#` comments by the missing feature). The test fails when a
//! test not on the list fails, and also when a listed test passes, so the list can only
//! shrink honestly: remove the line of a test that now passes.
//!
//! Set `SCANRAY_SVG_SUITE_REPORT=FILE` to also write one tab-separated line per test
//! (`path`, `pass`/`fail`, percent off, the distinct warnings); `bench/svg_suite.py` reads it and
//! prints the pass count per area.

#[allow(dead_code)]
mod common;

use scanray_svg::{render_svg, Fonts, SvgOptions};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The tolerance: at most 1% of the pixels off.
const MAX_OFF: f64 = 0.01;

fn suite_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/resvg-suite")
}

fn known_failures_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/resvg-known-failures.txt")
}

/// The list: test path (relative to `tests/`, without `.svg`) → reason.
fn known_failures() -> BTreeMap<String, String> {
    let text = std::fs::read_to_string(known_failures_file()).expect("read the known failures");
    let mut out = BTreeMap::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let (path, reason) = line
            .split_once(": ")
            .unwrap_or_else(|| panic!("known failures line {}: no `path: reason`", i + 1));
        assert!(
            !reason.trim().is_empty(),
            "known failures line {}: empty reason",
            i + 1
        );
        let dup = out.insert(path.trim().to_string(), reason.trim().to_string());
        assert!(dup.is_none(), "known failures line {}: {path} twice", i + 1);
    }
    out
}

/// One test's outcome.
struct Outcome {
    name: String,
    /// Fraction of pixels off; `None` when the render failed (error, panic, wrong size).
    off: Option<f64>,
    /// The distinct warnings, or the error.
    note: String,
}

impl Outcome {
    fn passed(&self) -> bool {
        self.off.is_some_and(|f| f <= MAX_OFF)
    }
}

fn run_one(root: &Path, fonts: &Fonts, svg: &Path) -> Outcome {
    let name = svg
        .strip_prefix(root.join("tests"))
        .unwrap()
        .with_extension("")
        .to_string_lossy()
        .replace('\\', "/");
    let (w, h, reference) = common::decode_png(&svg.with_extension("png"));
    let data = std::fs::read(svg).unwrap();
    let opts = SvgOptions {
        width: Some(w),
        fonts: fonts.clone(),
        base_dir: svg.parent().map(Path::to_path_buf),
        resources_dir: Some(root.to_path_buf()),
        ..SvgOptions::default()
    };
    let result =
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| render_svg(&data, &opts)));
    let (off, note) = match result {
        Err(_) => (None, "panicked".to_string()),
        Ok(Err(e)) => (None, format!("error: {e}")),
        Ok(Ok((canvas, warnings))) => {
            let mut seen: Vec<&str> = Vec::new();
            for w in &warnings {
                if !seen.contains(&w.message.as_str()) {
                    seen.push(&w.message);
                }
            }
            let note = seen.join(" | ");
            if (canvas.width(), canvas.height()) != (w, h) {
                let got = format!("{}x{}", canvas.width(), canvas.height());
                (None, format!("rendered {got}, reference {w}x{h}"))
            } else {
                (Some(common::fraction_off(&canvas, &reference)), note)
            }
        }
    };
    Outcome { name, off, note }
}

/// Renders every test, on as many threads as the machine has (each test is independent and
/// the outcome does not depend on the order).
fn run_suite() -> Vec<Outcome> {
    let root = suite_root();
    let svgs = common::list_svgs(&root.join("tests"));
    let fonts = common::suite_fonts(&root);
    let next = AtomicUsize::new(0);
    let out = Mutex::new(Vec::with_capacity(svgs.len()));
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(svg) = svgs.get(i) else { break };
                let o = run_one(&root, &fonts, svg);
                out.lock().unwrap().push(o);
            });
        }
    });
    let mut out = out.into_inner().unwrap();
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

/// `area: passed/total` per top-level folder, and the total.
fn per_area(outcomes: &[Outcome]) -> String {
    let mut areas: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    for o in outcomes {
        let area = o.name.split('/').next().unwrap_or("");
        let e = areas.entry(area).or_default();
        e.0 += usize::from(o.passed());
        e.1 += 1;
    }
    let mut s = String::new();
    for (a, (p, n)) in &areas {
        s.push_str(&format!("{a}: {p}/{n}\n"));
    }
    let p = outcomes.iter().filter(|o| o.passed()).count();
    s.push_str(&format!("total: {p}/{}\n", outcomes.len()));
    s
}

#[test]
fn the_suite_passes_except_its_known_failures() {
    let outcomes = run_suite();
    assert_eq!(
        outcomes.len(),
        888,
        "the copied half of the suite has 888 tests"
    );
    let known = known_failures();
    if let Ok(path) = std::env::var("SCANRAY_SVG_SUITE_REPORT") {
        let mut report = String::new();
        for o in &outcomes {
            let off = o
                .off
                .map_or("-".to_string(), |f| format!("{:.3}", f * 100.0));
            let verdict = if o.passed() { "pass" } else { "fail" };
            let note = o.note.replace(['\t', '\n'], " ");
            report.push_str(&format!("{}\t{verdict}\t{off}\t{note}\n", o.name));
        }
        std::fs::write(&path, report).expect("write the report");
    }
    println!("{}", per_area(&outcomes));
    let names: std::collections::BTreeSet<&str> =
        outcomes.iter().map(|o| o.name.as_str()).collect();
    let stale: Vec<&String> = known
        .keys()
        .filter(|k| !names.contains(k.as_str()))
        .collect();
    let new_failures: Vec<String> = outcomes
        .iter()
        .filter(|o| !o.passed() && !known.contains_key(&o.name))
        .map(|o| {
            let off = o
                .off
                .map_or("-".to_string(), |f| format!("{:.2}%", f * 100.0));
            format!("{} ({off} off; {})", o.name, o.note)
        })
        .collect();
    let now_passing: Vec<&str> = outcomes
        .iter()
        .filter(|o| o.passed() && known.contains_key(&o.name))
        .map(|o| o.name.as_str())
        .collect();
    assert!(
        new_failures.is_empty() && now_passing.is_empty() && stale.is_empty(),
        "tests failing that are not in {}: {new_failures:#?}\n\
         listed tests that now pass (remove their lines): {now_passing:#?}\n\
         listed tests that do not exist: {stale:#?}",
        known_failures_file().display()
    );
}

/// The comparison can fail: a blank canvas against a reference with shapes on it is off on
/// many pixels, and a known-failures line without a reason is refused.
#[test]
fn the_comparison_detects_a_wrong_render() {
    let png = suite_root().join("tests/shapes/rect/percentage-values-1.png");
    let (w, h, reference) = common::decode_png(&png);
    let blank = scanray_raster::Canvas::new(w, h).unwrap();
    assert!(common::fraction_off(&blank, &reference) > 0.05);
    for (path, reason) in known_failures() {
        assert!(path.ends_with(|c: char| c != '/') && !reason.is_empty());
    }
}
