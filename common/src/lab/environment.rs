//! The environment cube map, loaded only once a shader samples it. Until then the
//! step's `Frame` hands out a 1×1 black stand-in, which nothing samples.

use std::path::PathBuf;

use anyhow::{Context as _, Result};
use glow::HasContext;

use crate::shader::Program;
use crate::texture::{self, CubeMapDecode};

pub struct Environment {
    /// As chosen: a bundled cube map's name or a folder.
    pub name: String,
    folder: PathBuf,
    loaded: Option<glow::Texture>,
    /// Its faces being decoded since before the GL context was made, if it was guessed
    /// that the shader samples it.
    early: Option<CubeMapDecode>,
    stand_in: glow::Texture,
}

impl Environment {
    /// The chosen cube map, not loaded yet; [`super::Lab::prepare`] checked its folder.
    /// `early` is a decode already started.
    pub(super) fn new(
        gl: &glow::Context,
        name: &str,
        early: Option<CubeMapDecode>,
    ) -> Result<Environment> {
        let folder = super::environment_folder(name);
        Ok(Environment {
            name: name.to_string(),
            early: early.filter(|decode| decode.folder() == folder),
            folder,
            loaded: None,
            stand_in: black_cube_map(gl)?,
        })
    }

    /// What a step binds: the cube map if it is loaded, else the stand-in.
    pub fn texture(&self) -> glow::Texture {
        self.loaded.unwrap_or(self.stand_in)
    }

    pub fn is_loaded(&self) -> bool {
        self.loaded.is_some()
    }

    /// Loads the cube map if `program` samples it and it is not loaded yet.
    pub fn load_for(&mut self, gl: &glow::Context, program: &Program) -> Result<()> {
        if !program.samples_cube_map() || self.loaded.is_some() {
            return Ok(());
        }
        let texture = match self.early.take() {
            Some(decode) => decode.upload(gl),
            None => texture::load_cube_map(gl, &self.folder),
        };
        self.loaded = Some(texture.with_context(|| {
            format!(
                "the shader samples the environment cube map `{}`",
                self.name
            )
        })?);
        Ok(())
    }

    /// Switches to another cube map, loaded now if `program` samples it; on failure
    /// the current one stays.
    pub fn set(&mut self, gl: &glow::Context, name: &str, program: &Program) -> Result<()> {
        let folder = super::environment_folder(name);
        texture::check_cube_map_folder(&folder)?;
        let loaded = match program.samples_cube_map() {
            true => Some(texture::load_cube_map(gl, &folder)?),
            false => None,
        };
        self.free(gl);
        (self.name, self.folder, self.loaded) = (name.to_string(), folder, loaded);
        Ok(())
    }

    fn free(&mut self, gl: &glow::Context) {
        if let Some(texture) = self.loaded.take() {
            unsafe { gl.delete_texture(texture) };
        }
        self.early = None;
    }

    pub fn delete(&self, gl: &glow::Context) {
        unsafe {
            if let Some(texture) = self.loaded {
                gl.delete_texture(texture);
            }
            gl.delete_texture(self.stand_in);
        }
    }
}

/// A 1×1 black cube map: what a step binds while no shader samples the environment.
fn black_cube_map(gl: &glow::Context) -> Result<glow::Texture> {
    unsafe {
        let texture = gl.create_texture().map_err(|e| anyhow::anyhow!(e))?;
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(texture));
        for face in 0..6 {
            gl.tex_image_2d(
                glow::TEXTURE_CUBE_MAP_POSITIVE_X + face,
                0,
                glow::SRGB8_ALPHA8 as i32,
                1,
                1,
                0,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelUnpackData::Slice(Some(&[0, 0, 0, 255])),
            );
        }
        for (name, value) in [
            (glow::TEXTURE_MIN_FILTER, glow::NEAREST),
            (glow::TEXTURE_MAG_FILTER, glow::NEAREST),
        ] {
            gl.tex_parameter_i32(glow::TEXTURE_CUBE_MAP, name, value as i32);
        }
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
        Ok(texture)
    }
}
