//! What the tools share with their tests: the shader ball's geometry (the asset
//! generator and the mesh-density trade-off), the trade-offs' f64 mathematics, and an X
//! display for the windows (the bench's and the window tests').

pub mod ball;
pub mod display;
pub mod tradeoffs_math;
