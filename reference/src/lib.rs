//! An independent reference renderer in f64 that uses none of the lab's code: given the
//! same vertices, texture files and settings values ([`input`]), it has its own matrices,
//! rasterizer, texture filtering and one shading function per step that mirrors the
//! step's GLSL. The lab uses it to show one pixel's terms ([`pixel`]); the tests and
//! the trade-off report compare the GPU's frames with its frames.
//!
//! - [`input`]: what it is given, and the lab's fixed conventions;
//! - [`scene`]: the settings turned into f64 camera, light, vertices and textures;
//! - [`raster`]: GL's conventions (pixel centres, culling, clipping, the fill rule,
//!   LEQUAL, perspective-correct);
//! - [`srgb`]: the sRGB transfer function and 8-bit codes;
//! - [`sampling`]: mip chains, trilinear 2D and seamless cube lookups;
//! - [`faces`]: which file is a cube map's face, the rule the lab follows too;
//! - [`shading`]: the nine fragment shaders, with and without the guards;
//! - [`extremes`]: the probe's extreme cases and the limits the guards choose;
//! - [`fragment`]: one probe fragment's reference value and tolerance;
//! - [`image`]: a step's whole frame and the mask of pixels safe to compare;
//! - [`compare`]: GPU frame against reference frame;
//! - [`guards`]: the step shaders' guards as text, to rebuild the lab's formulas;
//! - [`pixel`]: one pixel's terms, without rendering the frame.

pub mod compare;
pub mod extremes;
pub mod faces;
pub mod fragment;
pub mod guards;
pub mod image;
pub mod input;
pub mod pixel;
pub mod raster;
pub mod sampling;
pub mod scene;
pub mod shading;
pub mod srgb;

pub use compare::{compare, Comparison, SrgbFrame, Tolerance, Tolerances};
pub use image::{interior_mask, render, ReferenceImage};
pub use input::{MaterialInput, Model, Orbit, View};
pub use pixel::{probe, PixelProbe};
pub use scene::{Scene, TextureCache};
pub use shading::Formulas;

/// A frame read back from a linear RGBA32F target: exact shader output.
pub struct FloatImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 4]>,
}

impl FloatImage {
    pub fn rgb(&self, x: u32, y: u32) -> glam::Vec3 {
        let [r, g, b, _] = self.pixels[(y * self.width + x) as usize];
        glam::Vec3::new(r, g, b)
    }

    pub fn non_finite_count(&self) -> usize {
        self.pixels
            .iter()
            .filter(|p| p.iter().any(|c| !c.is_finite()))
            .count()
    }
}
