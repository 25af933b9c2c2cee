//! The f64 reference frames (the renderer in reference/) of
//! every step at the lab's size, rendered once and shared by the rows that need them.

use std::sync::Arc;
use std::time::Instant;

use anyhow::Result;
use common::glow;
use reference::scene::Surface;
use reference::Formulas;

use super::frames::{self, HEIGHT, WIDTH};
use super::images::CodeImage;
use super::timing::Timing;

/// How often each reference frame is rendered for its time (it is slow and steady).
pub const TIMED_RUNS: usize = 3;

pub struct References {
    /// Reference codes of steps 1 to 9 (index 0 is step 1), unrounded.
    pub codes: Vec<CodeImage>,
    /// Pixels whose value does not depend on how an edge is resolved (the interior
    /// mask: all 8 neighbours show the same surface, or all show background).
    pub interior: Vec<bool>,
    /// Pixels whose centre shows the model (or the light marker), not the background.
    pub covered: Vec<bool>,
    /// Pixels whose centre shows the gold, `main_sphere`.
    pub main_sphere: Vec<bool>,
    /// CPU time of one reference frame, per step, on one thread.
    pub cpu_time: Vec<Timing>,
}

impl References {
    pub fn render(gl: &Arc<glow::Context>) -> Result<References> {
        // Steps 1 to 8 share the default scene; step 9 gives the inner sphere a glow.
        let default_lab = frames::lab(gl, all_steps::step(1), None)?;
        let glowing_lab = frames::lab(gl, all_steps::step(9), None)?;
        let default_scene = lab_check::probe::reference_frame_scene(
            &default_lab.model.data,
            &default_lab.settings,
            [WIDTH, HEIGHT],
            None,
        )?;
        let glowing_scene = lab_check::probe::reference_frame_scene(
            &glowing_lab.model.data,
            &glowing_lab.settings,
            [WIDTH, HEIGHT],
            None,
        )?;

        let interior = reference::interior_mask(&default_scene);
        let count = (WIDTH * HEIGHT) as usize;
        let hit = |i: usize| {
            let (x, y) = ((i as u32 % WIDTH) as i64, (i as u32 / WIDTH) as i64);
            default_scene.coverage().at(x, y)
        };
        let covered = (0..count).map(|i| hit(i).is_some()).collect();
        let main_sphere = (0..count)
            .map(|i| {
                hit(i).is_some_and(|h| {
                    matches!(default_scene.surface_of(h.triangle),
                        Surface::Shaded { name, .. } if name == "main_sphere")
                })
            })
            .collect();

        let mut codes = Vec::new();
        let mut cpu_time = Vec::new();
        for step in 1..=9 {
            let scene = if step == 9 {
                &glowing_scene
            } else {
                &default_scene
            };
            let mut times = Vec::new();
            let mut image = None;
            for _ in 0..TIMED_RUNS {
                let start = Instant::now();
                image = Some(reference::render(scene, step, Formulas::Lab));
                times.push(start.elapsed().as_secs_f64() * 1000.0);
            }
            let image = image.expect("rendered");
            let linear: Vec<[f64; 3]> = (0..count).map(|i| image.colour(i).to_array()).collect();
            codes.push(CodeImage::from_linear(WIDTH, HEIGHT, &linear));
            cpu_time.push(Timing::of(&times));
        }
        Ok(References {
            codes,
            interior,
            covered,
            main_sphere,
            cpu_time,
        })
    }

    pub fn step(&self, n: usize) -> &CodeImage {
        &self.codes[n - 1]
    }

    /// Interior pixels that show the model.
    pub fn interior_model(&self) -> Vec<bool> {
        (self.interior.iter().zip(&self.covered))
            .map(|(&i, &c)| i && c)
            .collect()
    }

    /// Interior pixels that show the gold.
    pub fn interior_gold(&self) -> Vec<bool> {
        (self.interior.iter().zip(&self.main_sphere))
            .map(|(&i, &g)| i && g)
            .collect()
    }

    /// Pixels near a silhouette, crease or depth step: where anti-aliasing matters.
    pub fn edges(&self) -> Vec<bool> {
        self.interior.iter().map(|&i| !i).collect()
    }
}
