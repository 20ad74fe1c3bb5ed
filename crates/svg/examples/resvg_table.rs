//! Prints the per-test resvg-suite table (markdown) for docs/svg.md:
//! `cargo run --release -p scanray-svg --example resvg_table`.

#[path = "../tests/common/mod.rs"]
mod common;

use scanray_raster::Antialias;

fn main() {
    let rows = common::run_suite(&[Antialias::Exact, Antialias::Supersample(4), Antialias::None]);
    println!(
        "Fraction of pixels whose largest channel difference from the reference exceeds \
         {}/255 (both over white), at the reference size.\n",
        common::THRESHOLD
    );
    print!("{}", common::markdown(&rows, &["exact", "ssaa4", "none"]));
    let worst = |k: usize| rows.iter().map(|r| r.off[k]).fold(0.0, f64::max) * 100.0;
    println!(
        "\nWorst test: exact {:.3}%, ssaa4 {:.3}%, none {:.3}%.",
        worst(0),
        worst(1),
        worst(2)
    );
}
