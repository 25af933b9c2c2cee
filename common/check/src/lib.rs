//! Judging a student's shader against the f64 reference: the exercise check
//! (`--check`, the window's verdict), the pixel probe (`--probe`, the Pixel section),
//! the trades' cost and error, and the one-frame commands (`--screenshot`, `--stats`)
//! under their time limit.

pub mod exercise;
pub mod oneshot;
pub mod probe;
pub mod trade;
pub mod watchdog;
