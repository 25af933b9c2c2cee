//! The nine steps, in lab order: what the handout, the tests and the tools go through.

use common::Step;

/// The nine steps, in lab order.
pub fn all_steps() -> Vec<Step> {
    vec![
        step01_basic::step(),
        step02_incoming::step(),
        step03_lambert::step(),
        step04_ambient::step(),
        step05_specular::step(),
        step06_normalized::step(),
        step07_fresnel::step(),
        step08_envmap::step(),
        step09_emissive::step(),
    ]
}

/// Step `n` (1 to 9).
pub fn step(n: usize) -> Step {
    all_steps().swap_remove(n - 1)
}
