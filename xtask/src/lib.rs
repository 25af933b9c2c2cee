//! What the tools share with their tests: the shader ball's geometry (the asset
//! generator and the mesh-density trade-off) and the trade-offs' f64 mathematics.

pub mod ball;
pub mod tradeoffs_math;
