//! Helpers shared by the integration tests of the `scanray` binary.

pub mod golden;
