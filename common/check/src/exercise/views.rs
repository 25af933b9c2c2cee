//! The views a shader is checked on: the step's default view, the settings of its lab
//! figures (with the shader under test, not the figure's), views that each isolate one
//! term or input of the step's shader, and varied cameras, lights and materials drawn
//! from a fixed seed. A view is added at the step whose section makes it tell something.

use std::path::PathBuf;

use anyhow::Result;
use toml::{Table, Value};

use lab_render::figures;
use lab_render::step::Step;
use lab_scene::settings::Settings;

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
    /// Another model than the lab's, drawn with its own defaults under the overrides.
    pub model: Option<PathBuf>,
    /// The one term of the step's shader this view shows alone (`the specular term`),
    /// for saying what differs when it fails.
    pub isolates: Option<&'static str>,
}

impl View {
    fn new(name: impl Into<String>, overrides: Table) -> View {
        View {
            name: name.into(),
            overrides,
            model: None,
            isolates: None,
        }
    }
}

/// The coarse sphere of the `coarse mesh` view.
pub fn coarse_model() -> PathBuf {
    lab_scene::assets::assets_dir().join("models/coarse_sphere.obj")
}

/// The textured sphere of the views that show the maps: its diffuse texture has
/// partial alpha and its specular map is coloured, which the default model's are not.
pub fn check_sphere_model() -> PathBuf {
    lab_scene::assets::assets_dir().join("models/check_sphere.obj")
}

/// The check sphere's one material (`common/scene/assets/models/check_sphere.mtl`).
const CHECK_SPHERE_MATERIAL: &str = "check_sphere";

/// The name of the view that moves only the light behind the camera: with `default`,
/// it tells whether a shader depends on the light at all.
pub const LIGHT_BEHIND_CAMERA: &str = "light behind the camera";

/// The check views of a step whose default settings are `defaults`.
pub fn list(step: &Step, defaults: &Settings) -> Result<Vec<View>> {
    let mut views = vec![View::new("default", Table::new())];
    for figure in figures::list(step)? {
        let mut overrides = figure.settings.clone();
        // The shader under test replaces the figure's; the check chooses the size.
        overrides.remove("fragment_shader");
        overrides.remove("size");
        // A figure that only changes the shader is the default view again.
        if views.iter().any(|view| view.overrides == overrides) {
            continue;
        }
        views.push(View::new(format!("figure {}", figure.name), overrides));
    }
    views.extend(isolating(step.number(), defaults));
    views.extend(seeded(defaults));
    Ok(views)
}

/// Every material of the defaults with `fields` set.
fn all_materials(defaults: &Settings, fields: &[(&str, Value)]) -> Value {
    let mut materials = Table::new();
    for name in defaults.materials.keys() {
        let material: Table = fields
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect();
        materials.insert(name.clone(), Value::Table(material));
    }
    Value::Table(materials)
}

/// The check sphere's material with `fields` set.
fn check_sphere(fields: Vec<(&str, Value)>) -> Value {
    Value::Table(table(vec![(
        CHECK_SPHERE_MATERIAL,
        Value::Table(table(fields)),
    )]))
}

/// The camera nearer the check sphere than its default, so that the sphere fills the
/// picture's height and each tile of its maps covers many pixels.
fn near_sphere() -> Value {
    Value::Table(table(vec![("distance", Value::Float(3.2))]))
}

fn colour(rgb: [f64; 3]) -> Value {
    Value::Array(rgb.into_iter().map(Value::Float).collect())
}

fn table(entries: Vec<(&str, Value)>) -> Table {
    entries
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect()
}

/// The views that see one mistake each the lab warns about, from the step that
/// introduces what they test.
fn isolating(step: u32, defaults: &Settings) -> Vec<View> {
    let mut views = alpha_views(defaults);
    if step >= 2 {
        views.extend(normal_and_light_views(defaults));
    }
    if step >= 5 {
        views.extend(specular_views(defaults));
    }
    if step >= 8 {
        views.extend(mirror_views(defaults));
    }
    if step >= 9 {
        views.extend(emissive_views(defaults));
    }
    views
}

fn black() -> Value {
    colour([0.0; 3])
}

/// No diffuse colour and no glow (step 9's default), so that one term shows.
fn only_reflection(defaults: &Settings) -> Value {
    all_materials(defaults, &[("diffuse", black()), ("emissive", black())])
}

/// §1: the fragment's alpha, from the material and not from a texel.
fn alpha_views(defaults: &Settings) -> Vec<View> {
    vec![
        // The fragment's alpha is the material's opacity; the shader ball is opaque.
        View::new(
            "alpha 0.5",
            table(vec![(
                "materials",
                all_materials(defaults, &[("alpha", Value::Float(0.5))]),
            )]),
        ),
        // A texel's alpha is not the fragment's; it shows only where the surface is
        // blended, so the sphere is drawn half transparent.
        View {
            model: Some(check_sphere_model()),
            ..View::new(
                "textured sphere, alpha 0.6",
                table(vec![
                    ("camera", near_sphere()),
                    (
                        "materials",
                        check_sphere(vec![("alpha", Value::Float(0.6))]),
                    ),
                ]),
            )
        },
    ]
}

/// Step 2 on: normals that are not renormalised, and the light where the eye is.
fn normal_and_light_views(defaults: &Settings) -> Vec<View> {
    // The light where the eye is: the light and eye directions are one.
    let camera = &defaults.camera;
    let light = table(vec![
        ("yaw_deg", Value::Float(camera.yaw_deg as f64)),
        ("pitch_deg", Value::Float(camera.pitch_deg as f64)),
        ("distance", Value::Float(camera.distance as f64 * 1.5)),
    ]);
    vec![
        // Large faces: an interpolated normal is up to a few % short between vertices.
        View {
            model: Some(coarse_model()),
            ..View::new("coarse mesh", Table::new())
        },
        View::new(
            LIGHT_BEHIND_CAMERA,
            table(vec![("light", Value::Table(light))]),
        ),
    ]
}

/// Step 5 on: the specular term alone, on the shader ball and on the specular map.
fn specular_views(defaults: &Settings) -> Vec<View> {
    // The highlight alone on the coloured specular map, wide (the sphere's exponent
    // is low) and near the middle: the light a little beside the camera and behind
    // it, so that its own small sphere is out of the picture.
    let camera = &defaults.camera;
    let light = table(vec![
        ("yaw_deg", Value::Float(camera.yaw_deg as f64 + 30.0)),
        ("pitch_deg", Value::Float(camera.pitch_deg as f64 + 10.0)),
        ("distance", Value::Float(8.0)),
    ]);
    vec![
        View {
            isolates: Some("the specular term"),
            ..View::new(
                "specular alone",
                table(vec![
                    ("environment", Value::String("None".into())),
                    ("ambient_colour_and_intensity", black()),
                    ("materials", only_reflection(defaults)),
                ]),
            )
        },
        View {
            model: Some(check_sphere_model()),
            isolates: Some("the specular term"),
            ..View::new(
                "specular map",
                table(vec![
                    ("environment", Value::String("None".into())),
                    ("ambient_colour_and_intensity", black()),
                    ("camera", near_sphere()),
                    ("light", Value::Table(light)),
                    (
                        "materials",
                        check_sphere(vec![("diffuse", black()), ("emissive", black())]),
                    ),
                ]),
            )
        },
    ]
}

/// Step 8 on: the mirror term alone, on the sky and on the Debug cube map.
fn mirror_views(defaults: &Settings) -> Vec<View> {
    [
        ("mirror alone", "Sky"),
        ("mirror alone on the Debug cube map", "Debug"),
    ]
    .into_iter()
    .map(|(name, environment)| {
        let light = table(vec![("colour_and_intensity", black())]);
        View {
            isolates: Some("the mirror (environment) term"),
            ..View::new(
                name,
                table(vec![
                    ("environment", Value::String(environment.into())),
                    ("light", Value::Table(light)),
                    ("ambient_colour_and_intensity", black()),
                    ("materials", only_reflection(defaults)),
                ]),
            )
        }
    })
    .collect()
}

/// Step 9 on: every material glowing, and the emissive term alone.
fn emissive_views(defaults: &Settings) -> Vec<View> {
    vec![
        // Every material glows, in a colour unlike its diffuse one.
        View::new(
            "emissive varied",
            table(vec![(
                "materials",
                all_materials(defaults, &[("emissive", colour([0.05, 0.3, 0.45]))]),
            )]),
        ),
        View {
            isolates: Some("the emissive term"),
            ..View::new(
                "emissive alone",
                table(vec![
                    ("environment", Value::String("None".into())),
                    (
                        "light",
                        Value::Table(table(vec![("colour_and_intensity", black())])),
                    ),
                    ("ambient_colour_and_intensity", black()),
                    (
                        "materials",
                        all_materials(defaults, &[("emissive", colour([0.6, 0.25, 0.1]))]),
                    ),
                ]),
            )
        },
    ]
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

/// Varied views, each with the light on the side of the model the camera sees and above
/// its horizon (the lab's pitch is negative above the model), so that each is lit.
fn seeded(defaults: &Settings) -> Vec<View> {
    let mut random = Random(SEED);
    let names = ["grazing light", "high exponent", "varied", "varied"];
    (0..SEEDED_VIEWS)
        .map(|i| {
            let r = &mut random;
            let mut camera = Table::new();
            let camera_yaw = r.between(-180.0, 180.0);
            camera.insert("yaw_deg".into(), camera_yaw.into());
            camera.insert("pitch_deg".into(), r.between(-60.0, 10.0).into());
            let scale = r.between(0.8, 1.2);
            camera.insert(
                "distance".into(),
                (defaults.camera.distance as f64 * scale).into(),
            );
            let mut light = Table::new();
            let light_yaw = camera_yaw + r.between(-70.0, 70.0);
            light.insert("yaw_deg".into(), light_yaw.into());
            // Near 0 the light skims the model.
            let pitch = if i == 0 {
                r.between(-4.0, -1.0)
            } else {
                r.between(-80.0, -15.0)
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
            View::new(format!("seeded {}: {}", i + 1, names[i]), overrides)
        })
        .collect()
}
