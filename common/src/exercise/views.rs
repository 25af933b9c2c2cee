//! The views a shader is checked on: the step's default view, the settings of its lab
//! figures (with the shader under test, not the figure's), and varied cameras, lights
//! and materials drawn from a fixed seed, among them a grazing light and a high exponent.

use anyhow::Result;
use toml::{Table, Value};

use crate::figures;
use crate::settings::Settings;
use crate::step::Step;

/// The seed of the varied views: fixed, so every run and every machine checks the same.
pub const SEED: u64 = 16;

/// How many views come from the seed.
pub const SEEDED_VIEWS: usize = 4;

/// One check view: settings laid over the step's defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    /// E.g. `default`, `figure half-vector`, `seeded 1: grazing light`.
    pub name: String,
    pub overrides: Table,
}

/// The check views of a step whose default settings are `defaults`.
pub fn list(step: &Step, defaults: &Settings) -> Result<Vec<View>> {
    let mut views = vec![View {
        name: "default".to_string(),
        overrides: Table::new(),
    }];
    for figure in figures::list(step)? {
        let mut overrides = figure.settings.clone();
        // The shader under test replaces the figure's; the check chooses the size.
        overrides.remove("fragment_shader");
        overrides.remove("size");
        // A figure that only changes the shader is the default view again.
        if views.iter().any(|view| view.overrides == overrides) {
            continue;
        }
        views.push(View {
            name: format!("figure {}", figure.name),
            overrides,
        });
    }
    views.extend(seeded(defaults));
    Ok(views)
}

/// A small, well-mixed generator (SplitMix64): the same numbers everywhere.
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn between(&mut self, low: f64, high: f64) -> f64 {
        // Rounded so that a view's settings read well in a report.
        ((low + (high - low) * self.next()) * 1000.0).round() / 1000.0
    }

    fn colour(&mut self, low: f64, high: f64) -> Value {
        Value::Array(
            (0..3)
                .map(|_| Value::Float(self.between(low, high)))
                .collect(),
        )
    }
}

fn seeded(defaults: &Settings) -> Vec<View> {
    let mut random = Random(SEED);
    let names = ["grazing light", "high exponent", "varied", "varied"];
    (0..SEEDED_VIEWS)
        .map(|i| {
            let r = &mut random;
            let mut camera = Table::new();
            camera.insert("yaw_deg".into(), r.between(-180.0, 180.0).into());
            camera.insert("pitch_deg".into(), r.between(-60.0, 10.0).into());
            let scale = r.between(0.8, 1.2);
            camera.insert(
                "distance".into(),
                (defaults.camera.distance as f64 * scale).into(),
            );
            let mut light = Table::new();
            light.insert("yaw_deg".into(), r.between(-180.0, 180.0).into());
            // The lab's pitch is negative above the model; near 0 the light skims it.
            let pitch = if i == 0 {
                r.between(-4.0, -1.0)
            } else {
                r.between(-85.0, 30.0)
            };
            light.insert("pitch_deg".into(), pitch.into());
            light.insert("colour_and_intensity".into(), r.colour(0.4, 1.2));
            let mut materials = Table::new();
            for name in defaults.materials.keys() {
                let mut material = Table::new();
                material.insert("diffuse".into(), r.colour(0.05, 0.95));
                material.insert("specular".into(), r.colour(0.05, 0.95));
                let exponent = if i == 1 {
                    r.between(800.0, 1500.0)
                } else {
                    r.between(1.0, 200.0)
                };
                material.insert("specular_exponent".into(), exponent.into());
                materials.insert(name.clone(), Value::Table(material));
            }
            let mut overrides = Table::new();
            overrides.insert("camera".into(), Value::Table(camera));
            overrides.insert("light".into(), Value::Table(light));
            overrides.insert("ambient_colour_and_intensity".into(), r.colour(0.0, 0.3));
            overrides.insert("materials".into(), Value::Table(materials));
            View {
                name: format!("seeded {}: {}", i + 1, names[i]),
                overrides,
            }
        })
        .collect()
}
