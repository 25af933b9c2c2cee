//! The running lab: model, program, cube map, light and settings, and the one frame
//! renderer that both the window and `--screenshot` use.

use std::path::Path;
use std::sync::Arc;

use anyhow::Result;
use glam::Vec4Swizzles;
use glow::HasContext;

mod environment;
mod prepare;

use crate::figures::Figure;
use crate::light_sphere::LightSphere;
use crate::model::Model;
use crate::reload::{Reload, ShaderReloader};
use crate::shader::{build_program, vertex_shader_path, Program};
use crate::step::{Frame, Step};
pub use environment::{Environment, Polled};
use lab_scene::cli::Options;
use lab_scene::settings::{self, Settings, CLEAR_COLOUR};
pub use prepare::{Prepared, Preparing};

/// What a failed build or reload says: the error, and that drawing goes on.
fn kept_last_good(error: &str) -> String {
    format!("error: {error}\n(keeping the last good shader)")
}

fn reload_message(outcome: &Reload) -> String {
    match outcome {
        Reload::Loaded(message) => message.clone(),
        Reload::Failed(message) => kept_last_good(message),
    }
}

pub struct Lab {
    pub step: Step,
    pub settings: Settings,
    pub model: Model,
    pub program: Program,
    /// Watches the shader files and rebuilds `program` when they change.
    pub reloader: ShaderReloader,
    /// The environment cube map, loaded when a shader samples it.
    pub environment: Environment,
    light_sphere: LightSphere,
    /// Warnings to show the user (printed by the window or the screenshot).
    pub messages: Vec<String>,
    /// The lab figure shown (`--figure`, the panel's Figure combo), if any.
    pub figure: Option<String>,
    /// A material's texture was loaded since [`Lab::take_textures_changed`] was last asked.
    textures_changed: bool,
    /// The speed–accuracy trades picked (`--trade`, the panel's Trade section).
    pub trade: crate::trade_state::Active,
}

impl Lab {
    /// Loads the step's scene: its defaults, then `--settings`, then the other flags.
    pub fn new(gl: &Arc<glow::Context>, step: Step, options: &Options) -> Result<Lab> {
        Lab::from_prepared(gl, Lab::prepare(step, options)?, None)
    }

    /// The part of [`Lab::new`] that needs the GL context: uploads and builds, and loads
    /// the textures the program samples (the cube map later, with `wake`: see
    /// [`Preparing::finish_while_loading`]).
    fn from_prepared(
        gl: &Arc<glow::Context>,
        prepared: Prepared,
        wake: Option<Arc<dyn Fn() + Send + Sync>>,
    ) -> Result<Lab> {
        let Prepared {
            step,
            settings,
            data,
            mut messages,
            figure,
            fragment_shader,
            sources,
            early_cube_map,
            early_maps,
        } = prepared;
        let mut model = Model::upload_without_maps(gl, data)?;
        model.add_early_maps(early_maps);

        let program = build_program(
            gl,
            (&vertex_shader_path(), &sources.0),
            (&fragment_shader, &sources.1),
        )?;
        let reloader = ShaderReloader::new(&vertex_shader_path(), &fragment_shader, Some(sources));
        let mut environment = Environment::new(gl, &settings.environment, early_cube_map)?;
        match wake {
            Some(wake) => environment.start_loading(gl, &program, wake)?,
            None => environment.load_for(gl, &program)?,
        }
        messages.extend(model.load_maps(gl, |sampler| program.is_active(sampler)).1);

        let light_sphere = LightSphere::new(gl)?;
        // SAFETY: a state call on the context, current on this thread (the contract of
        // every `gl` here).
        unsafe { gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS) };
        Ok(Lab {
            step,
            settings,
            model,
            program,
            reloader,
            environment,
            light_sphere,
            messages,
            figure,
            textures_changed: false,
            trade: crate::trade_state::Active::from_command_line(),
        })
    }

    /// Draws one frame into the bound framebuffer's `viewport` (x, y, width, height).
    pub fn render(&mut self, gl: &Arc<glow::Context>, viewport: [i32; 4]) {
        self.render_inside(gl, viewport, viewport);
    }

    /// As [`Lab::render`], but only the pixel at `pixel` (GL's window coordinates) is
    /// cleared and shaded: what the frame has there, at the cost of one pixel's shading.
    pub fn render_pixel(&mut self, gl: &Arc<glow::Context>, viewport: [i32; 4], pixel: [i32; 2]) {
        self.render_inside(gl, viewport, [pixel[0], pixel[1], 1, 1]);
    }

    fn render_inside(&mut self, gl: &Arc<glow::Context>, viewport: [i32; 4], scissor: [i32; 4]) {
        let [x, y, width, height] = viewport;
        if width <= 0 || height <= 0 {
            return; // a minimised window: nothing to draw
        }
        (self.trade).swap_in(gl, &mut self.program, &self.reloader.fragment);
        let centre = self.model.centre();
        let world_to_view = self.settings.camera.world_to_view(centre);
        let planes = self.settings.camera.planes(centre, self.model.radius());
        let view_to_clip = settings::view_to_clip_between(width as f32 / height as f32, planes);
        let light_position = self.settings.light.position(centre);
        let [sx, sy, sw, sh] = scissor;
        // SAFETY: state calls on the context, current on this thread; they take no names.
        unsafe {
            // egui switches sRGB encoding off while it paints: the 3D pass wants it on.
            gl.enable(glow::FRAMEBUFFER_SRGB);
            gl.viewport(x, y, width, height);
            // Only the view's rectangle (or the one pixel) is cleared and drawn.
            gl.enable(glow::SCISSOR_TEST);
            gl.scissor(sx, sy, sw, sh);
            gl.clear_color(CLEAR_COLOUR.x, CLEAR_COLOUR.y, CLEAR_COLOUR.z, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        self.trade.after_clear(gl);
        // SAFETY: as above; the program is this context's, made by `build_program`.
        unsafe {
            gl.enable(glow::DEPTH_TEST);
            gl.depth_func(glow::LEQUAL);
            gl.enable(glow::CULL_FACE);
            gl.cull_face(glow::BACK);
            gl.use_program(Some(*self.program.program));
        }
        self.program.begin_frame();
        let view_space_light = (world_to_view * light_position.extend(1.0)).xyz();
        let light = &self.settings.light;
        self.program
            .set_uniform(gl, "viewSpaceLightPosition", view_space_light);
        self.program
            .set_uniform(gl, "lightColourAndIntensity", light.colour_and_intensity);
        self.program.set_uniform(
            gl,
            "ambientLightColourAndIntensity",
            self.settings.ambient_colour_and_intensity,
        );
        let mut frame = Frame {
            gl,
            program: &mut self.program,
            world_to_view,
            environment_map: self.environment.texture(),
        };
        (self.step.set_uniforms)(&mut frame);
        self.model.draw(
            gl,
            &mut self.program,
            &self.settings.materials,
            view_to_clip,
            world_to_view,
        );
        let unset = self.program.end_frame();
        self.messages.extend(unset);

        let light_radius = 0.03 * self.model.radius();
        self.light_sphere.draw(
            gl,
            view_to_clip * world_to_view,
            light_position,
            light_radius,
        );
        // SAFETY: state calls that take no names.
        unsafe {
            gl.use_program(None);
            gl.disable(glow::SCISSOR_TEST);
        }
        self.trade.swap_out(&mut self.program);
    }

    /// The fragment shader file in use.
    pub fn fragment_shader(&self) -> &Path {
        &self.reloader.fragment
    }

    /// Rebuilds the program if a shader file changed; a failure keeps the old program.
    /// The outcome is also added to `messages`.
    pub fn check_shaders(&mut self, gl: &Arc<glow::Context>) -> Option<Reload> {
        let environment = &mut self.environment;
        let accept = |program: &Program| environment.load_for(gl, program);
        let outcome = self
            .reloader
            .rebuild_if_changed(gl, &mut self.program, accept)?;
        self.after_build(gl, &outcome);
        self.messages.push(reload_message(&outcome));
        Some(outcome)
    }

    /// Rebuilds the program from the files even if they are unchanged (the window's F5),
    /// with the same rules and messages; `None` if a file cannot be read just now.
    pub fn reload_shaders(&mut self, gl: &Arc<glow::Context>) -> Option<Reload> {
        self.reloader.forget_sources();
        let environment = &mut self.environment;
        let accept = |program: &Program| environment.load_for(gl, program);
        let outcome = (self.reloader).reload_if_changed_with(gl, &mut self.program, accept)?;
        self.after_build(gl, &outcome);
        self.messages.push(reload_message(&outcome));
        Some(outcome)
    }

    /// Switches to another fragment shader file, with the same rules as a reload.
    pub fn set_fragment_shader(&mut self, gl: &Arc<glow::Context>, path: &Path) -> Option<Reload> {
        let (watching, wake) = (self.reloader.is_watching(), self.reloader.wake());
        self.reloader = ShaderReloader::new(&vertex_shader_path(), path, None);
        if watching {
            self.reloader.watch_and_wake(wake);
        }
        let own = path == self.step.fragment_shader;
        self.settings.fragment_shader = (!own).then(|| path.to_path_buf());
        let environment = &mut self.environment;
        let accept = |program: &Program| environment.load_for(gl, program);
        let outcome = (self.reloader).reload_if_changed_with(gl, &mut self.program, accept);
        if let Some(outcome) = &outcome {
            self.after_build(gl, outcome);
        }
        if let Some(Reload::Failed(message)) = &outcome {
            self.messages.push(kept_last_good(message));
        }
        outcome
    }

    /// After a new program: the material textures it samples that are not loaded yet.
    fn after_build(&mut self, gl: &Arc<glow::Context>, outcome: &Reload) {
        if let Reload::Loaded(_) = outcome {
            let program = &self.program;
            let (changed, warnings) = self.model.load_maps(gl, |s| program.is_active(s));
            self.textures_changed |= changed;
            self.messages.extend(warnings);
            crate::reload::phases::mark("built");
        }
    }

    /// Whether a material texture was loaded since this was last asked (the window's
    /// thumbnails then need it).
    pub fn take_textures_changed(&mut self) -> bool {
        std::mem::take(&mut self.textures_changed)
    }

    /// The step's default settings for the model in use (which they keep).
    pub fn defaults(&self) -> Settings {
        let mut settings = step_defaults(&self.step, &self.model.data);
        settings.model = self.settings.model.clone();
        settings
    }

    /// Shows a lab figure, or with `None` the step's default view: the step's defaults
    /// with the figure's settings and shader. The model and the view's size stay; on
    /// failure everything stays as it was.
    pub fn set_figure(&mut self, gl: &Arc<glow::Context>, figure: Option<&Figure>) -> Result<()> {
        let mut settings = self.defaults();
        settings.size = self.settings.size;
        if let Some(figure) = figure {
            settings = figure.apply(&settings)?;
        }
        if settings.environment != self.environment.name {
            self.set_environment(gl, &settings.environment)?;
        }
        let shader =
            (settings.fragment_shader.clone()).unwrap_or_else(|| self.step.fragment_shader.clone());
        self.settings = settings;
        self.set_fragment_shader(gl, &shader);
        self.figure = figure.map(|f| f.name.clone());
        Ok(())
    }

    /// Loads another model; the camera and light distances and the materials are reset
    /// to its defaults. On failure the current model stays. Texture files the two
    /// models share are not loaded again.
    pub fn set_model(&mut self, gl: &Arc<glow::Context>, path: &Path) -> Result<()> {
        let mut model = Model::upload_without_maps(gl, lab_scene::obj::load_obj(path)?)?;
        model.take_textures_from(&mut self.model);
        let program = &self.program;
        let (_, warnings) = model.load_maps(gl, |sampler| program.is_active(sampler));
        model.forget_unused_textures();
        model.data.warnings.extend(warnings);
        let data = &model.data;
        let defaults = Settings::for_model(data.aabb_min, data.aabb_max, &data.materials);
        self.settings.camera.distance = defaults.camera.distance;
        self.settings.light.distance = defaults.light.distance;
        self.settings.materials = defaults.materials;
        self.settings.model_radius = defaults.model_radius;
        self.settings.model =
            (path != lab_scene::assets::default_model_path()).then(|| path.to_path_buf());
        self.messages.extend(model.data.warnings.iter().cloned());
        self.model = model;
        self.textures_changed = true;
        Ok(())
    }

    /// Switches the environment cube map, loading it now if the shader samples it; on
    /// failure the current one stays.
    pub fn set_environment(&mut self, gl: &Arc<glow::Context>, name_or_dir: &str) -> Result<()> {
        let warnings = self.environment.set(gl, name_or_dir, &self.program)?;
        self.messages.extend(warnings);
        self.settings.environment = name_or_dir.to_string();
        Ok(())
    }

    /// Uploads the next face of a cube map being loaded while the window draws, if one
    /// is decoded. If it cannot be loaded and the program samples it, that program
    /// cannot draw, and the error is returned; otherwise it is a warning, and the cube
    /// map is loaded again when a shader samples it.
    pub fn poll_environment(&mut self, gl: &Arc<glow::Context>) -> Result<Polled> {
        // A shader or a picture that waited for it found it broken: the program in use,
        // the one the window opened with, samples it too.
        if let Some(error) = self.environment.take_failure() {
            if self.program.samples_cube_map() {
                anyhow::bail!("{error}");
            }
        }
        match self.environment.poll(gl) {
            Err(e) if !self.program.samples_cube_map() => {
                self.messages.push(format!("warning: {e:#}"));
                Ok(Polled::Done)
            }
            polled => polled,
        }
    }

    /// Waits for the rest of a cube map that the window is loading, if the program
    /// samples it: a picture that is saved never shows the stand-in.
    pub fn finish_loading(&mut self, gl: &Arc<glow::Context>) -> Result<()> {
        self.environment.load_for(gl, &self.program)
    }

    /// Moves time on: the light animation.
    pub fn advance(&mut self, seconds: f32) {
        self.settings.animate(seconds);
    }

    /// Prints and forgets the pending messages.
    pub fn print_messages(&mut self) {
        for message in self.messages.drain(..) {
            eprintln!("{message}");
        }
    }
}

/// The original program's defaults for a model, with the step's own change to them.
pub fn step_defaults(step: &Step, data: &lab_scene::obj::ObjData) -> Settings {
    let mut settings = Settings::for_model(data.aabb_min, data.aabb_max, &data.materials);
    (step.adjust_defaults)(&mut settings);
    settings
}
