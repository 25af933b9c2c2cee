//! Deterministic value noise: an integer hash on a lattice, smoothly interpolated.
//! No random-number crate, so every run (and every platform) gives the same lattice.

use glam::Vec2;

/// Hashes a lattice point to [0, 1). The mixing steps are Chris Wellons' "lowbias32".
fn hash(x: i32, y: i32, seed: u32) -> f32 {
    let mut h = (x as u32).wrapping_mul(0x8da6_b343)
        ^ (y as u32).wrapping_mul(0xd816_3841)
        ^ seed.wrapping_mul(0xcb1a_b31f);
    h ^= h >> 16;
    h = h.wrapping_mul(0x7feb_352d);
    h ^= h >> 15;
    h = h.wrapping_mul(0x846c_a68b);
    h ^= h >> 16;
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// Value noise in [0, 1]: lattice values blended with a smoothstep, so no creases.
pub fn value_noise(p: Vec2, seed: u32) -> f32 {
    let cell = p.floor();
    let f = p - cell;
    let w = f * f * (Vec2::splat(3.0) - 2.0 * f);
    let (x, y) = (cell.x as i32, cell.y as i32);
    let bottom = hash(x, y, seed) + (hash(x + 1, y, seed) - hash(x, y, seed)) * w.x;
    let top = hash(x, y + 1, seed) + (hash(x + 1, y + 1, seed) - hash(x, y + 1, seed)) * w.x;
    bottom + (top - bottom) * w.y
}

/// Fractal sum of `octaves` noise layers, each twice as fine and half as strong;
/// normalised back to [0, 1].
pub fn fractal_noise(p: Vec2, octaves: u32, seed: u32) -> f32 {
    let (mut sum, mut weight, mut total) = (0.0, 1.0, 0.0);
    let mut p = p;
    for octave in 0..octaves {
        sum += value_noise(p, seed.wrapping_add(octave)) * weight;
        total += weight;
        weight *= 0.5;
        // Rotate a little between octaves so the lattice axes do not line up.
        p = Vec2::new(p.x * 1.6 - p.y * 1.2, p.x * 1.2 + p.y * 1.6);
    }
    sum / total
}
