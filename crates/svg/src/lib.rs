//! `scanray-svg`: renders SVG files with scanray's rasterizer, parsed by usvg.
#![forbid(unsafe_code)]
