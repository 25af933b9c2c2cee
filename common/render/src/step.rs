//! What a step crate hands to `common`: its name, its fragment shader, and the few lines
//! of setup its lab section adds.

use std::path::{Path, PathBuf};

use glam::Mat4;

use crate::shader::{Program, UniformValue};
use lab_scene::settings::Settings;

/// One step of the lab.
#[derive(Clone)]
pub struct Step {
    /// The crate name, e.g. `step05_specular`.
    pub name: &'static str,
    /// The lab section, e.g. `5. Specular lighting, part 1`.
    pub title: &'static str,
    /// The step's `shaders/fragment.glsl`, read from disk so edits show without a rebuild.
    pub fragment_shader: PathBuf,
    /// The step this one builds on (`None` at step 1): its shader is where the exercise
    /// starts, its mistakes can still be made, its shader is in the panel's list.
    pub previous: Option<fn() -> Step>,
    /// Uniforms and textures the section adds, set after the light and before the draw.
    pub set_uniforms: fn(&mut Frame),
    /// Changes to the default scene that show the section's effect.
    pub adjust_defaults: fn(&mut Settings),
}

impl Step {
    pub fn new(
        name: &'static str,
        title: &'static str,
        fragment_shader: impl Into<PathBuf>,
    ) -> Step {
        Step {
            name,
            title,
            fragment_shader: fragment_shader.into(),
            previous: None,
            set_uniforms: |_| {},
            adjust_defaults: |_| {},
        }
    }

    /// The step with `previous` as the one it builds on.
    pub fn after(self, previous: fn() -> Step) -> Step {
        Step {
            previous: Some(previous),
            ..self
        }
    }

    /// The step before this one, if any.
    pub fn previous(&self) -> Option<Step> {
        self.previous.map(|previous| previous())
    }

    /// The steps up to this one, step 1 first.
    pub fn lineage(&self) -> Vec<Step> {
        let mut steps = vec![self.clone()];
        while let Some(previous) = steps.last().and_then(Step::previous) {
            steps.push(previous);
        }
        steps.reverse();
        steps
    }

    /// The step crate's folder, which holds its `shaders/`, `figures/` and `mistakes/`.
    pub fn folder(&self) -> &Path {
        let shaders = self.fragment_shader.parent().unwrap_or(Path::new("."));
        shaders.parent().unwrap_or(Path::new("."))
    }

    /// The lab section the step is, from its crate name (`step05_specular` → 5).
    pub fn number(&self) -> u32 {
        let digits: String = (self.name.chars())
            .skip_while(|c| !c.is_ascii_digit())
            .take_while(char::is_ascii_digit)
            .collect();
        digits.parse().unwrap_or(0)
    }
}

/// The path of a file in the calling crate, e.g. `shader_path!("shaders/fragment.glsl")`.
#[macro_export]
macro_rules! shader_path {
    ($file:literal) => {
        concat!(env!("CARGO_MANIFEST_DIR"), "/", $file)
    };
}

/// What a step's `set_uniforms` can use while a frame is drawn: the lab's `renderFrame`.
pub struct Frame<'a> {
    pub gl: &'a glow::Context,
    pub program: &'a mut Program,
    pub world_to_view: Mat4,
    /// The cube map selected in the UI (or by `--envmap`).
    pub environment_map: glow::Texture,
}

impl Frame<'_> {
    pub fn set_uniform(&mut self, name: &str, value: impl UniformValue) {
        self.program.set_uniform(self.gl, name, value);
    }

    pub fn bind_texture(&self, unit: u32, target: u32, texture: glow::Texture) {
        crate::model::bind_texture(self.gl, unit, target, texture);
    }
}
