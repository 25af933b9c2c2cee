//! A cube map's faces uploaded one by one as they are decoded, so that frames can be
//! drawn between them.

use std::sync::{mpsc, Arc};

use anyhow::{anyhow, bail, Result};
use glow::HasContext;

use super::super::limits::check_upload;
use super::super::{allocate, upload_level, ColourSpace};
use super::{CubeMapDecode, Decoded, CUBE_FACES};
use crate::gl_name::GlName;

/// A cube map whose faces are uploaded as they are decoded, while frames go on.
pub struct CubeMapUpload {
    pub(super) decode: CubeMapDecode,
    pub(super) texture: GlName<glow::Texture>,
    pub(super) max_side: u32,
    pub(super) storage: bool,
    /// How many faces are uploaded.
    pub(super) faces: usize,
}

/// What [`CubeMapUpload::next_face`] did.
pub enum Uploading {
    /// Not all six faces are in yet.
    Pending(CubeMapUpload),
    /// The complete, mipmapped cube map.
    Done(GlName<glow::Texture>),
}

impl CubeMapUpload {
    /// `wake` is called (on a decoding thread) each time a face is ready to be uploaded,
    /// and when the decoding ends.
    pub fn on_face(&self, wake: Arc<dyn Fn() + Send + Sync>) {
        if let Ok(mut slot) = self.decode.wake.lock() {
            *slot = Some(wake);
        }
    }

    /// How many of the six faces are uploaded.
    pub fn faces(&self) -> usize {
        self.faces
    }

    /// Uploads the next face if it is decoded (with `wait`, once it is), or finishes the
    /// texture once the six are in. On an error the texture is deleted (dropped).
    pub fn next_face(self, gl: &glow::Context, wait: bool) -> Result<Uploading> {
        let decoded = match wait {
            true => self.decode.decoded.recv().ok(),
            false => match self.decode.decoded.try_recv() {
                Ok(decoded) => Some(decoded),
                Err(mpsc::TryRecvError::Empty) => return Ok(Uploading::Pending(self)),
                Err(mpsc::TryRecvError::Disconnected) => None,
            },
        };
        let outcome = match decoded {
            Some(Decoded::Face(face, levels)) => self.upload_face(gl, face, levels),
            Some(Decoded::Done(Ok(()))) if self.faces == CUBE_FACES.len() => {
                finish(gl, *self.texture);
                return Ok(Uploading::Done(self.texture));
            }
            Some(Decoded::Done(Err(e))) => Err(e),
            Some(Decoded::Done(Ok(()))) | None => Err(anyhow!(
                "cube map {}: its decoding stopped before all six faces were read",
                self.decode.folder.display()
            )),
        };
        if outcome.is_err() {
            // SAFETY: unbinding needs no name; the texture itself went with `self`.
            unsafe { gl.bind_texture(glow::TEXTURE_CUBE_MAP, None) };
        }
        outcome.map(Uploading::Pending)
    }

    /// Uploads the rest of the faces, waiting for each, and makes the texture.
    pub fn finish(mut self, gl: &glow::Context) -> Result<GlName<glow::Texture>> {
        loop {
            match self.next_face(gl, true)? {
                Uploading::Done(texture) => return Ok(texture),
                Uploading::Pending(rest) => self = rest,
            }
        }
    }

    fn upload_face(
        mut self,
        gl: &glow::Context,
        face: usize,
        levels: Vec<image::RgbaImage>,
    ) -> Result<CubeMapUpload> {
        let (size, max) = (levels[0].width(), self.max_side);
        if size > max {
            bail!(
                "cube map {}: its {size}×{size} faces are larger than this driver allows \
                 ({max}×{max}); try smaller faces",
                self.decode.folder.display()
            );
        }
        // SAFETY: the texture is this context's, which is current on this thread.
        unsafe { gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(*self.texture)) };
        if face == 0 {
            self.storage = allocate(gl, glow::TEXTURE_CUBE_MAP, &levels, ColourSpace::Srgb);
        }
        let target = glow::TEXTURE_CUBE_MAP_POSITIVE_X + face as u32;
        for (level, image) in levels.iter().enumerate() {
            upload_level(gl, target, level, image, ColourSpace::Srgb, self.storage);
        }
        // Frames are drawn between faces: leave no half-made texture bound.
        // SAFETY: unbinding needs no name.
        unsafe { gl.bind_texture(glow::TEXTURE_CUBE_MAP, None) };
        drop(levels); // the driver holds the face now
        check_upload(gl).map_err(|e| {
            anyhow!(
                "cube map {}: its {size}×{size} faces could not be uploaded: {e}; \
                 try smaller faces (this driver allows at most {max}×{max}, memory permitting)",
                self.decode.folder.display()
            )
        })?;
        self.faces += 1;
        Ok(self)
    }
}

/// The sampling parameters of a complete cube map.
fn finish(gl: &glow::Context, texture: glow::Texture) {
    let parameters = [
        (glow::TEXTURE_MIN_FILTER, glow::LINEAR_MIPMAP_LINEAR),
        (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
        (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
        (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
        (glow::TEXTURE_WRAP_R, glow::CLAMP_TO_EDGE),
    ];
    // SAFETY: the upload's texture, of the context current on this thread.
    unsafe { gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(texture)) };
    for (name, value) in parameters {
        // SAFETY: a parameter of the bound texture.
        unsafe { gl.tex_parameter_i32(glow::TEXTURE_CUBE_MAP, name, value as i32) };
    }
    // SAFETY: unbinding needs no name.
    unsafe { gl.bind_texture(glow::TEXTURE_CUBE_MAP, None) };
}
