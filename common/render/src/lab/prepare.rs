//! What a lab reads before there is a GL context, on a thread of its own while the
//! window (or the headless context) is made.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Result;

use super::{step_defaults, Lab};
use crate::figures;
use crate::model::Model;
use crate::shader::read_source;
use crate::shader::vertex_shader_path;
use crate::step::Step;
use crate::texture::{self, CubeMapDecode};
use lab_scene::assets::{default_model_path, environment_folder};
use lab_scene::cli::Options;
use lab_scene::settings::Settings;
use lab_scene::settings_file;

/// What a lab reads before there is a GL context: the settings, the model's data, the
/// shader sources, and, when the shader declares a cube map, its faces being decoded.
/// All of it can be made on another thread while the window and its context are made.
pub struct Prepared {
    pub(super) step: Step,
    pub(super) settings: Settings,
    pub(super) data: lab_scene::obj::ObjData,
    pub(super) messages: Vec<String>,
    pub(super) figure: Option<String>,
    pub(super) fragment_shader: PathBuf,
    pub(super) sources: (String, String),
    pub(super) early_cube_map: Option<CubeMapDecode>,
    /// The material maps the shader's text names, decoded (those that could be).
    pub(super) early_maps: Vec<(PathBuf, texture::ColourSpace, Vec<image::RgbaImage>)>,
}

/// [`Lab::prepare`] on a thread of its own, so that it overlaps the making of a window
/// or a headless context; [`Preparing::finish`] then needs the context.
pub struct Preparing(std::thread::JoinHandle<Result<Prepared>>);

impl Preparing {
    pub fn start(step: Step, options: &Options) -> Preparing {
        Preparing::start_with(step, options, false)
    }

    /// For a window, which draws before the cube map is in: its decoding gives way to
    /// the rest (see [`CubeMapDecode::start_early`]).
    pub fn start_for_window(step: Step, options: &Options) -> Preparing {
        Preparing::start_with(step, options, true)
    }

    fn start_with(step: Step, options: &Options, background: bool) -> Preparing {
        let options = options.clone();
        Preparing(std::thread::spawn(move || {
            Lab::prepare_with(step, &options, background)
        }))
    }

    pub fn finish(self, gl: &Arc<glow::Context>) -> Result<Lab> {
        Lab::from_prepared(gl, self.join()?, None)
    }

    /// As [`Self::finish`], but a cube map decoding since the start is uploaded between
    /// frames by [`Lab::poll_environment`], and the stand-in is drawn until it is
    /// complete: for the window, whose first frame then waits for none of it. `wake` is
    /// called from a decoding thread each time a face is ready.
    pub fn finish_while_loading(
        self,
        gl: &Arc<glow::Context>,
        wake: Arc<dyn Fn() + Send + Sync>,
    ) -> Result<Lab> {
        Lab::from_prepared(gl, self.join()?, Some(wake))
    }

    fn join(self) -> Result<Prepared> {
        match self.0.join() {
            Ok(prepared) => prepared,
            Err(_) => anyhow::bail!("loading the scene failed unexpectedly"),
        }
    }
}

impl Lab {
    /// The part of [`Lab::new`] that needs no GL context.
    pub fn prepare(step: Step, options: &Options) -> Result<Prepared> {
        Lab::prepare_with(step, options, false)
    }

    fn prepare_with(step: Step, options: &Options, background: bool) -> Result<Prepared> {
        let file = options
            .settings
            .as_deref()
            .map(settings_file::read)
            .transpose()?;
        // As the settings are applied: `--set model=` over `--model` over the file.
        let model_path = settings_file::model_of_sets(&options.set)
            .or_else(|| options.model.clone())
            .or_else(|| file.as_ref().and_then(settings_file::model_of))
            .unwrap_or_else(default_model_path);
        let data = lab_scene::obj::load_obj(&model_path)?;
        let mut settings = step_defaults(&step, &data);
        let figure = (options.figure.as_deref())
            .map(|name| figures::find(&step, name))
            .transpose()?;
        if let Some(figure) = &figure {
            settings = figure.apply(&settings)?;
        }
        let mut messages = data.warnings.clone();
        if let (Some(mut file), Some(path)) = (file, &options.settings) {
            let source = path.display().to_string();
            messages.extend(settings_file::upgrade(&mut file, data.centre(), &source));
            settings = settings_file::merge_noting(&settings, &file, &source, &mut messages)?;
        }
        let settings = options.apply_noting(settings, &mut messages)?;

        let fragment_shader =
            (settings.fragment_shader.clone()).unwrap_or_else(|| step.fragment_shader.clone());
        let sources = (
            read_source(&vertex_shader_path())?,
            read_source(&fragment_shader)?,
        );
        let folder = environment_folder(&settings.environment);
        messages.extend(texture::check_cube_map_folder(&folder)?);
        // Only a guess from the text: whether the program samples it is known once linked.
        let early_cube_map = (sources.1.contains("samplerCube"))
            .then(|| CubeMapDecode::start_early(&folder, background))
            .flatten();
        // Meanwhile, on this thread, the material maps the shader's text names.
        let early_maps = (Model::maps_to_decode_early(&data, &sources.1).into_iter())
            .filter_map(|(path, space)| {
                texture::decode_early(&path, space).map(|levels| (path, space, levels))
            })
            .collect();
        Ok(Prepared {
            step,
            settings,
            data,
            messages,
            figure: figure.map(|f| f.name),
            fragment_shader,
            sources,
            early_cube_map,
            early_maps,
        })
    }
}
