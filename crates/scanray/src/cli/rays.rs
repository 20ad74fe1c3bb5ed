//! `scanray rays`: batch ray queries against a triangle mesh, for scripts.
//!
//! Input `--rays`: an N×6 float32 (or float64) `.npy` array, rows `ox oy oz dx dy dz`.
//! Output `--out`: N×4 float32, rows `t prim u v` (`t = inf`, `prim = -1`, `u = v = 0` on a
//! miss); float64 instead when the mesh has 2²⁴ triangles or more, so that every primitive
//! id stays exact (float32 holds every integer below 2²⁴). With `--occluded`, N×1 float32
//! of 1.0 (occluded in `(0, ∞)`) or 0.0. Build and intersection times go to stderr, I/O
//! excluded: the intersection time is the batch query call alone, without reading the rays
//! or formatting and writing the hits. With `--stats`, the BVH statistics.

use super::output::write_atomic;
use super::CliError;
use scanray_trace::{thread_pool, Accel, BuildOptions, Hit32, Ray32};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `scanray rays`.
#[derive(Debug, clap::Args)]
pub struct RaysArgs {
    /// Triangle mesh (.obj or .ply).
    #[arg(long)]
    pub mesh: PathBuf,
    /// Rays: N×6 float32 .npy (origin, direction).
    #[arg(long)]
    pub rays: PathBuf,
    /// Output .npy: N×4 float32 hits (t, prim, u, v), or N×1 with --occluded.
    #[arg(long)]
    pub out: PathBuf,
    /// Threads for building and tracing (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Answer occlusion (any hit) instead of closest hit.
    #[arg(long)]
    pub occluded: bool,
    /// Print BVH statistics and SAH costs.
    #[arg(long)]
    pub stats: bool,
}

fn read_rays(path: &PathBuf) -> Result<Vec<Ray32>, CliError> {
    let err = |e: &dyn std::fmt::Display| CliError(format!("{}: {e}", path.display()));
    let bytes = std::fs::read(path).map_err(|e| err(&e))?;
    let npy = npyz::NpyFile::new(&bytes[..]).map_err(|e| err(&e))?;
    let shape = npy.shape().to_vec();
    if shape.len() != 2 || shape[1] != 6 {
        return Err(err(&format!(
            "expected an N×6 array, found shape {shape:?}"
        )));
    }
    if npy.order() != npyz::Order::C {
        return Err(err(&"expected a C-ordered array (numpy's default)"));
    }
    let data: Vec<f32> = match npy.dtype() {
        npyz::DType::Plain(t) if t.type_char() == npyz::TypeChar::Float && t.size_field() == 4 => {
            npy.into_vec::<f32>().map_err(|e| err(&e))?
        }
        npyz::DType::Plain(t) if t.type_char() == npyz::TypeChar::Float && t.size_field() == 8 => {
            npy.into_vec::<f64>()
                .map_err(|e| err(&e))?
                .into_iter()
                .map(|x| x as f32)
                .collect()
        }
        d => {
            return Err(err(&format!(
                "expected float32 rays, found dtype {}",
                d.descr()
            )))
        }
    };
    Ok(data
        .chunks_exact(6)
        .map(|r| Ray32::new([r[0], r[1], r[2]], [r[3], r[4], r[5]]))
        .collect())
}

/// Largest primitive count whose ids (and the miss marker −1) are all exact in float32.
const F32_EXACT_IDS: usize = 1 << 24;

fn npy_bytes<T: npyz::AutoSerialize + Copy>(
    data: &[T],
    shape: &[u64],
) -> Result<Vec<u8>, CliError> {
    use npyz::WriterBuilder;
    let mut buf = Vec::with_capacity(std::mem::size_of_val(data) + 128);
    let mut w = npyz::WriteOptions::new()
        .default_dtype()
        .shape(shape)
        .writer(&mut buf)
        .begin_nd()?;
    w.extend(data.iter().copied())?;
    w.finish()?;
    Ok(buf)
}

/// Runs `scanray rays`.
pub fn run(args: RaysArgs) -> Result<(), CliError> {
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if threads == 0 {
        return Err(CliError("--threads must be at least 1".into()));
    }
    let mesh = scanray_mesh::load(&args.mesh)?;
    for w in &mesh.warnings {
        eprintln!("scanray: warning: {w}");
    }
    let rays = read_rays(&args.rays)?;
    let pool = thread_pool(threads).map_err(|e| CliError(format!("thread pool: {e}")))?;
    let opts = BuildOptions {
        stats: args.stats,
        ..Default::default()
    };

    let t0 = Instant::now();
    let accel = pool
        .install(|| Accel::build_with(&mesh.positions, &mesh.indices, opts))
        .map_err(|e| CliError(format!("{}: {e}", args.mesh.display())))?;
    let build = t0.elapsed();
    if let Some(s) = accel.stats() {
        eprintln!("{s}");
    }

    // Timed: the library's batch query alone (the result is a Vec<Hit32> / Vec<bool>);
    // formatting the .npy rows and writing the file are I/O and come after.
    enum Answer {
        Hits(Vec<Hit32>),
        Occluded(Vec<bool>),
    }
    let t1 = Instant::now();
    let answer = if args.occluded {
        Answer::Occluded(if threads == 1 {
            accel.occluded_serial(&rays)
        } else {
            pool.install(|| accel.occluded(&rays))
        })
    } else {
        Answer::Hits(if threads == 1 {
            accel.intersect_serial(&rays)
        } else {
            pool.install(|| accel.intersect(&rays))
        })
    };
    let trace = t1.elapsed();
    let wide_ids = mesh.indices.len() >= F32_EXACT_IDS;
    let (data, shape) = match &answer {
        Answer::Occluded(occ) => {
            let data: Vec<f64> = occ.iter().map(|&o| if o { 1.0 } else { 0.0 }).collect();
            (data, [rays.len() as u64, 1])
        }
        Answer::Hits(hits) => {
            // f64 rows (t, prim, u, v); written as f32 when every id is exact there.
            let data: Vec<f64> = hits
                .iter()
                .flat_map(|h: &Hit32| {
                    if h.is_hit() {
                        [
                            f64::from(h.t),
                            f64::from(h.prim),
                            f64::from(h.u),
                            f64::from(h.v),
                        ]
                    } else {
                        [f64::INFINITY, -1.0, 0.0, 0.0]
                    }
                })
                .collect();
            (data, [rays.len() as u64, 4])
        }
    };
    let n = rays.len() as f64;
    eprintln!(
        "build: {:.3} ms ({} triangles, {threads} threads)",
        build.as_secs_f64() * 1e3,
        mesh.indices.len()
    );
    eprintln!(
        "intersect: {:.3} ms for {} rays ({:.3} Mrays/s, {})",
        trace.as_secs_f64() * 1e3,
        rays.len(),
        n / trace.as_secs_f64().max(1e-12) / 1e6,
        if args.occluded {
            "occluded"
        } else {
            "closest hit"
        }
    );
    let bytes = if wide_ids && !args.occluded {
        npy_bytes(&data, &shape)?
    } else {
        // Exact: t, u, v are f32 values and the ids are below 2^24.
        let narrow: Vec<f32> = data.iter().map(|&x| x as f32).collect();
        npy_bytes(&narrow, &shape)?
    };
    write_atomic(&args.out, &bytes)
}
