//! `scanray-scene`: reads TOML scene files into [`scanray_trace::scene::Scene`].
//!
//! Every error reads `file:line:column: message`.
#![forbid(unsafe_code)]
