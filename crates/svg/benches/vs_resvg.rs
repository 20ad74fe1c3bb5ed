//! scanray against resvg in one process: every SVG of the copied half of resvg's test suite
//! parsed and rendered to pixels by both libraries, alternating file by file, each file's
//! time the best of `--repeats` runs (default 3).
//!
//! The work per file is the same on both sides: usvg parses the bytes into a tree (with the
//! suite's fonts and file reads under the file's folder), the renderer draws it at the
//! reference PNG's width into a fresh RGBA8 buffer; no PNG encoding. scanray: `render_svg`;
//! resvg: `usvg::Tree::from_data` and `resvg::render` into a `tiny_skia::Pixmap`. Files that
//! either side rejects are left out of both totals and counted. Totals per area are printed;
//! `--json FILE` also writes them (`bench/vs_resvg.py` does, for `bench/report.py`).
//!
//! `cargo bench -p scanray-svg --bench vs_resvg -- [--repeats N] [--json FILE]`

#[allow(dead_code)]
#[path = "../tests/common/mod.rs"]
mod common;

use scanray_svg::{render_svg, Fonts, SvgOptions};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

fn scanray(data: &[u8], svg: &Path, root: &Path, fonts: &Fonts, width: u32) -> Option<Duration> {
    let opts = SvgOptions {
        width: Some(width),
        fonts: fonts.clone(),
        base_dir: svg.parent().map(Path::to_path_buf),
        resources_dir: Some(root.to_path_buf()),
        ..SvgOptions::default()
    };
    let start = Instant::now();
    let (canvas, _) = render_svg(data, &opts).ok()?;
    let took = start.elapsed();
    std::hint::black_box(canvas);
    Some(took)
}

fn resvg(
    data: &[u8],
    svg: &Path,
    db: &Arc<usvg::fontdb::Database>,
    width: u32,
) -> Option<Duration> {
    let opts = usvg::Options {
        resources_dir: svg.parent().map(Path::to_path_buf),
        fontdb: db.clone(),
        ..usvg::Options::default()
    };
    let start = Instant::now();
    let tree = usvg::Tree::from_data(data, &opts).ok()?;
    let size = tree.size();
    let scale = width as f32 / size.width();
    let height = (size.height() * scale).ceil().max(1.0) as u32;
    let mut pixmap = resvg::tiny_skia::Pixmap::new(width, height)?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    let took = start.elapsed();
    std::hint::black_box(pixmap);
    Some(took)
}

#[derive(Default)]
struct Area {
    files: usize,
    scanray: Duration,
    resvg: Duration,
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let repeats: usize = value("--repeats").map_or(3, |v| v.parse().expect("--repeats N"));
    let json = value("--json");

    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/resvg-suite");
    let files: Vec<_> = common::list_svgs(&root.join("tests"))
        .into_iter()
        .filter(|p| p.with_extension("png").exists())
        .collect();
    let fonts = common::suite_fonts(&root);
    let db = Arc::new(fonts.database().clone());

    let mut areas: BTreeMap<String, Area> = BTreeMap::new();
    let (mut rejected_scanray, mut rejected_resvg) = (0usize, 0usize);
    for svg in &files {
        let data = std::fs::read(svg).expect("read the SVG");
        let (width, _, _) = common::decode_png(&svg.with_extension("png"));
        let (mut best_s, mut best_r) = (Duration::MAX, Duration::MAX);
        let (mut ok_s, mut ok_r) = (true, true);
        for _ in 0..repeats.max(1) {
            match scanray(&data, svg, &root, &fonts, width) {
                Some(t) => best_s = best_s.min(t),
                None => ok_s = false,
            }
            match resvg(&data, svg, &db, width) {
                Some(t) => best_r = best_r.min(t),
                None => ok_r = false,
            }
        }
        rejected_scanray += usize::from(!ok_s);
        rejected_resvg += usize::from(!ok_r);
        if !(ok_s && ok_r) {
            continue;
        }
        let rel = svg.strip_prefix(root.join("tests")).unwrap();
        let area = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy()
            .into_owned();
        let a = areas.entry(area).or_default();
        a.files += 1;
        a.scanray += best_s;
        a.resvg += best_r;
    }

    let total = areas.values().fold(Area::default(), |acc, a| Area {
        files: acc.files + a.files,
        scanray: acc.scanray + a.scanray,
        resvg: acc.resvg + a.resvg,
    });
    println!("| area | files | scanray | resvg | resvg / scanray |");
    println!("|---|---:|---:|---:|---:|");
    let row = |name: &str, a: &Area| {
        println!(
            "| {name} | {} | {:.3} s | {:.3} s | {:.2}x |",
            a.files,
            a.scanray.as_secs_f64(),
            a.resvg.as_secs_f64(),
            a.resvg.as_secs_f64() / a.scanray.as_secs_f64().max(1e-12)
        )
    };
    for (name, a) in &areas {
        row(name, a);
    }
    row("all", &total);
    println!("rejected: scanray {rejected_scanray}, resvg {rejected_resvg}");

    if let Some(path) = json {
        let entry = |a: &Area| {
            format!(
                "\"files\": {}, \"scanray_s\": {}, \"resvg_s\": {}",
                a.files,
                a.scanray.as_secs_f64(),
                a.resvg.as_secs_f64()
            )
        };
        let rows: Vec<String> = areas
            .iter()
            .map(|(name, a)| format!("{{\"area\": \"{name}\", {}}}", entry(a)))
            .collect();
        let text = format!(
            "{{\"repeats\": {repeats}, \"rows\": [{}], \"total\": {{{}}}, \
             \"rejected\": {{\"scanray\": {rejected_scanray}, \"resvg\": {rejected_resvg}}}}}\n",
            rows.join(", "),
            entry(&total)
        );
        std::fs::write(&path, text).expect("write the JSON");
    }
}
