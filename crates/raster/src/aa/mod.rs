//! Antialiased primitives that are not polygons: Wu lines ([`wu`]) and exact-area disks,
//! ellipses and circle outlines ([`conic`]).
//!
//! Like the rest of the crate they emit coverage (a pixel and a value in [0, 1]); only the
//! [`crate::Canvas`] methods defined here blend it.

mod conic;
mod wu;

pub use conic::{disk_coverage, ellipse_coverage, ring_coverage};
pub use wu::wu_line;
