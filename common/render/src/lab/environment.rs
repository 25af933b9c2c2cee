//! The environment cube map, loaded only once a shader samples it. Until then the
//! step's `Frame` hands out a 1×1 black stand-in, which nothing samples. The window may
//! also draw with the stand-in while the faces are still being decoded and uploaded
//! ([`Environment::start_loading`]); a picture that is saved never does.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context as _, Result};
use glow::HasContext;

use crate::gl_name::GlName;
use crate::shader::Program;
use crate::texture::{self, CubeMapDecode, CubeMapUpload, Uploading};

pub struct Environment {
    /// As chosen: a bundled cube map's name or a folder.
    pub name: String,
    folder: PathBuf,
    loaded: Option<GlName<glow::Texture>>,
    /// Its faces being decoded since before the GL context was made, if it was guessed
    /// that the shader samples it.
    early: Option<CubeMapDecode>,
    /// Its faces being uploaded one by one between frames, since the window opened.
    loading: Option<CubeMapUpload>,
    /// Why that loading failed, when a shader or a picture waited for it.
    failed: Option<String>,
    stand_in: GlName<glow::Texture>,
}

/// What [`Environment::poll`] did.
#[derive(Debug, PartialEq, Eq)]
pub enum Polled {
    /// Nothing: no cube map is being loaded, or its next face is not decoded yet.
    Idle,
    /// One more face is uploaded; the next may be waiting.
    Face,
    /// The loading is over: the next frame draws with the complete cube map (or, after
    /// a warning, with the stand-in still).
    Done,
}

impl Environment {
    /// The chosen cube map, not loaded yet; [`super::Lab::prepare`] checked its folder.
    /// `early` is a decode already started.
    pub(super) fn new(
        gl: &Arc<glow::Context>,
        name: &str,
        early: Option<CubeMapDecode>,
    ) -> Result<Environment> {
        let folder = lab_scene::assets::environment_folder(name);
        Ok(Environment {
            name: name.to_string(),
            early: early.filter(|decode| decode.folder() == folder),
            folder,
            loaded: None,
            loading: None,
            failed: None,
            stand_in: black_cube_map(gl)?,
        })
    }

    /// What a step binds: the cube map if it is loaded, else the stand-in.
    pub fn texture(&self) -> glow::Texture {
        **self.loaded.as_ref().unwrap_or(&self.stand_in)
    }

    pub fn is_loaded(&self) -> bool {
        self.loaded.is_some()
    }

    /// Whether its faces are still being uploaded while the stand-in is drawn.
    pub fn is_loading(&self) -> bool {
        self.loading.is_some()
    }

    /// Loads the cube map if `program` samples it and it is not loaded yet, waiting for
    /// the rest of a load in progress.
    pub fn load_for(&mut self, gl: &Arc<glow::Context>, program: &Program) -> Result<()> {
        if !program.samples_cube_map() || self.loaded.is_some() {
            return Ok(());
        }
        let was_loading = self.loading.is_some();
        let texture = match (self.loading.take(), self.early.take()) {
            (Some(upload), _) => upload.finish(gl),
            (None, Some(decode)) => decode.upload(gl),
            (None, None) => texture::load_cube_map(gl, &self.folder),
        };
        let texture = texture.with_context(|| self.sampled_by_shader());
        if let (Err(e), true) = (&texture, was_loading) {
            self.failed = Some(format!("{e:#}"));
        }
        self.loaded = Some(texture?);
        Ok(())
    }

    /// As [`Self::load_for`], but a decode started early is uploaded face by face by
    /// [`Self::poll`] while the stand-in is drawn; `wake` is called from a decoding
    /// thread each time a face is ready.
    pub fn start_loading(
        &mut self,
        gl: &Arc<glow::Context>,
        program: &Program,
        wake: Arc<dyn Fn() + Send + Sync>,
    ) -> Result<()> {
        if !program.samples_cube_map() || self.loaded.is_some() || self.loading.is_some() {
            return Ok(());
        }
        let Some(decode) = self.early.take() else {
            return self.load_for(gl, program);
        };
        let upload = decode
            .begin_upload(gl)
            .with_context(|| self.sampled_by_shader())?;
        upload.on_face(wake);
        self.loading = Some(upload);
        Ok(())
    }

    /// Uploads the next decoded face of a load in progress, if one is ready. On an
    /// error the stand-in stays and nothing is loading any more.
    pub fn poll(&mut self, gl: &glow::Context) -> Result<Polled> {
        let Some(upload) = self.loading.take() else {
            return Ok(Polled::Idle);
        };
        let had = upload.faces();
        match upload.next_face(gl, false) {
            Ok(Uploading::Pending(upload)) => {
                let polled = match upload.faces() > had {
                    true => Polled::Face,
                    false => Polled::Idle,
                };
                self.loading = Some(upload);
                Ok(polled)
            }
            Ok(Uploading::Done(texture)) => {
                self.loaded = Some(texture);
                Ok(Polled::Done)
            }
            Err(e) => Err(e.context(self.sampled_by_shader())),
        }
    }

    /// Why the load the window went on drawing during failed, once, if a shader or a
    /// picture that waited for it found out first.
    pub fn take_failure(&mut self) -> Option<String> {
        self.failed.take()
    }

    fn sampled_by_shader(&self) -> String {
        format!(
            "the shader samples the environment cube map `{}`",
            self.name
        )
    }

    /// Switches to another cube map, loaded now if `program` samples it; on failure
    /// the current one stays. The warnings name the faces that exist twice.
    pub fn set(
        &mut self,
        gl: &Arc<glow::Context>,
        name: &str,
        program: &Program,
    ) -> Result<Vec<String>> {
        let folder = lab_scene::assets::environment_folder(name);
        let warnings = texture::check_cube_map_folder(&folder)?;
        let loaded = match program.samples_cube_map() {
            true => Some(texture::load_cube_map(gl, &folder)?),
            false => None,
        };
        // The old cube map (loaded, or half uploaded) is deleted as it is replaced.
        (self.loading, self.early, self.failed) = (None, None, None);
        (self.name, self.folder, self.loaded) = (name.to_string(), folder, loaded);
        Ok(warnings)
    }
}

/// A 1×1 black cube map: what a step binds while no shader samples the environment,
/// or while it loads.
fn black_cube_map(gl: &Arc<glow::Context>) -> Result<GlName<glow::Texture>> {
    let texture = GlName::create(gl)?;
    // SAFETY: the texture is this context's, which is current on this thread.
    unsafe { gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(*texture)) };
    for face in 0..6 {
        let texel = glow::PixelUnpackData::Slice(Some(&[0, 0, 0, 255]));
        let (target, format) = (glow::TEXTURE_CUBE_MAP_POSITIVE_X + face, glow::SRGB8_ALPHA8);
        // SAFETY: the bound texture's face, 1×1, from one RGBA texel.
        unsafe {
            gl.tex_image_2d(
                target,
                0,
                format as i32,
                1,
                1,
                0,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                texel,
            )
        };
    }
    // The loaded cube map's sampling, so that drawing with it after the stand-in
    // needs no new shader variant (llvmpipe compiles one per sampler state).
    for (name, value) in [
        (glow::TEXTURE_MIN_FILTER, glow::LINEAR_MIPMAP_LINEAR),
        (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
        (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
        (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
        (glow::TEXTURE_WRAP_R, glow::CLAMP_TO_EDGE),
    ] {
        // SAFETY: a parameter of the bound texture.
        unsafe { gl.tex_parameter_i32(glow::TEXTURE_CUBE_MAP, name, value as i32) };
    }
    // SAFETY: unbinding needs no name.
    unsafe { gl.bind_texture(glow::TEXTURE_CUBE_MAP, None) };
    Ok(texture)
}
