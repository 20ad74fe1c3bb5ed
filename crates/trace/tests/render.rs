//! Whole-image properties: bit-identical for any thread count, scale invariance at 1e-3 and
//! 1e3, the sample pattern's determinism, progress reporting and error cases.

use common::{demo_scene, srgb8, v};
use scanray_testkit::scenes as common;
use scanray_trace::Object;
use scanray_trace::Sphere;
use scanray_trace::TraceError;
use scanray_trace::{render, RenderOptions, MAX_PIXELS};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

#[test]
fn same_image_for_1_2_and_4_threads() {
    for samples in [1, 4, 3] {
        let s = demo_scene(48, 36, samples, 1.0);
        let imgs: Vec<_> = [1, 2, 4]
            .iter()
            .map(|&t| {
                render(
                    &s,
                    &RenderOptions {
                        threads: Some(t),
                        progress: None,
                    },
                )
                .unwrap()
            })
            .collect();
        for im in &imgs[1..] {
            assert_eq!(im.pixels, imgs[0].pixels, "samples = {samples}");
            assert_eq!(im.stats, imgs[0].stats);
        }
    }
}

#[test]
fn scale_invariance_at_1e_minus_3_and_1e3() {
    for (w, h, samples) in [(96, 72, 1), (48, 36, 4)] {
        let base = render(&demo_scene(w, h, samples, 1.0), &RenderOptions::default()).unwrap();
        // the scene must exercise the mirror, glass and shadows: not a flat image
        assert!(
            base.stats.rays > 2 * (w * h * samples) as u64,
            "{}",
            base.stats.rays
        );
        for s in [1e-3, 1e3] {
            let img = render(&demo_scene(w, h, samples, s), &RenderOptions::default()).unwrap();
            // 1e-3 and 1e3 are not powers of two, so the rounding differs; the offsets scale
            // with the scene, so the linear images agree to f32 rounding and the 8-bit
            // images are identical
            let mut worst = 0.0f32;
            for (a, b) in base.pixels.iter().zip(&img.pixels) {
                for k in 0..3 {
                    worst = worst.max((a[k] - b[k]).abs());
                    assert_eq!(srgb8(a[k]), srgb8(b[k]), "scale {s}: 8-bit values differ");
                }
            }
            assert!(worst <= 1e-5, "scale {s}: linear difference {worst}");
        }
    }
}

#[test]
fn samples_average_and_are_deterministic() {
    let s = demo_scene(24, 18, 9, 1.0);
    let a = render(&s, &RenderOptions::default()).unwrap();
    let b = render(&s, &RenderOptions::default()).unwrap();
    assert_eq!(a.pixels, b.pixels);
    assert_ne!(
        a.pixels,
        render(&demo_scene(24, 18, 1, 1.0), &RenderOptions::default())
            .unwrap()
            .pixels
    );
}

#[test]
fn progress_counts_every_tile() {
    let s = demo_scene(40, 20, 1, 1.0); // 3 × 2 tiles of 16
    let last = Arc::new(AtomicU64::new(0));
    let calls = Arc::new(AtomicU64::new(0));
    let (l, c) = (last.clone(), calls.clone());
    let opts = RenderOptions {
        threads: Some(2),
        progress: Some(Arc::new(move |done, total| {
            assert_eq!(total, 6);
            l.fetch_max(done, Ordering::Relaxed);
            c.fetch_add(1, Ordering::Relaxed);
        })),
    };
    render(&s, &opts).unwrap();
    assert_eq!(last.load(Ordering::Relaxed), 6);
    assert_eq!(calls.load(Ordering::Relaxed), 6);
}

#[test]
fn invalid_scenes_are_errors() {
    let ok = demo_scene(8, 8, 1, 1.0);
    let o = RenderOptions::default();
    let mut s = ok.clone();
    s.image.width = 0;
    assert_eq!(render(&s, &o).unwrap_err(), TraceError::ZeroImageSize);
    let mut s = ok.clone();
    s.image.width = 10_000;
    s.image.height = 10_000;
    assert!(matches!(
        render(&s, &o).unwrap_err(),
        TraceError::TooManyPixels {
            limit: MAX_PIXELS,
            ..
        }
    ));
    let mut s = ok.clone();
    s.image.samples = 0;
    assert_eq!(render(&s, &o).unwrap_err(), TraceError::ZeroSamples);
    let mut s = ok.clone();
    s.camera.look_at = s.camera.eye;
    assert!(matches!(
        render(&s, &o).unwrap_err(),
        TraceError::BadCamera(_)
    ));
    let mut s = ok.clone();
    s.camera.up = s.camera.eye - s.camera.look_at;
    assert!(matches!(
        render(&s, &o).unwrap_err(),
        TraceError::BadCamera(_)
    ));
    let mut s = ok.clone();
    s.camera.fov_deg = 180.0;
    assert!(matches!(
        render(&s, &o).unwrap_err(),
        TraceError::BadCamera(_)
    ));
    let mut s = ok.clone();
    s.camera.eye.x = f64::NAN;
    assert!(matches!(
        render(&s, &o).unwrap_err(),
        TraceError::BadCamera(_)
    ));
    let mut s = ok.clone();
    s.objects.push(Object {
        shape: Arc::new(Sphere::new(v(0., 0., 0.), 1.0).unwrap()),
        material: 99,
    });
    assert!(matches!(
        render(&s, &o).unwrap_err(),
        TraceError::MissingMaterial { material: 99, .. }
    ));
    let mut s = ok.clone();
    s.materials[0].diffuse = f64::INFINITY;
    assert!(matches!(
        render(&s, &o).unwrap_err(),
        TraceError::NonFinite(_)
    ));
    let mut s = ok.clone();
    s.lights[1] = scanray_trace::Light::Directional {
        direction: v(0., 0., 0.),
        color: v(1., 1., 1.),
    };
    assert_eq!(
        render(&s, &o).unwrap_err(),
        TraceError::BadLight { light: 1 }
    );
    for e in [TraceError::ZeroImageSize, TraceError::ZeroSamples] {
        assert!(!e.to_string().is_empty());
    }
}
