//! One pixel, term by term: the reference's values of the step's shader at one pixel
//! of the lab's frame, beside what the GPU drew there. `--probe X,Y` prints them; the
//! window's Pixel section shows them.

use std::fmt::{self, Write as _};
use std::sync::Arc;

use anyhow::{bail, Result};
use glam::DVec3;
use glow::HasContext;
use reference::pixel::Seen;
use reference::sampling::srgb_code;
pub use reference::{PixelProbe, TextureCache};

mod text;
pub mod yours;

pub use text::vector;
pub use text::{format_value, format_with_raw, probe_lines, raw_of, reference_lines};

use lab_render::headless::{RenderTarget, TargetFormat};
use lab_render::lab::Lab;
use lab_scene::obj::ObjData;
use lab_scene::settings::Settings;

/// The model as the reference takes it: the uploaded vertices and triangles.
pub fn reference_chunks(data: &ObjData) -> Vec<reference::input::Chunk> {
    (data.chunks.iter())
        .map(|c| reference::input::Chunk {
            material: c.material,
            first_index: c.first_index,
            index_count: c.index_count,
        })
        .collect()
}

/// The scene's numbers as the reference takes them: the settings' values, falling back
/// to the MTL file's for a material the settings do not name.
pub fn reference_view(data: &ObjData, settings: &Settings) -> reference::View {
    let orbit = |yaw_deg, pitch_deg, distance| reference::Orbit {
        yaw_deg,
        pitch_deg,
        distance,
    };
    let (camera, light) = (&settings.camera, &settings.light);
    let materials = (data.materials.iter())
        .map(|m| {
            let current = settings.materials.get(&m.name);
            reference::MaterialInput {
                name: m.name.clone(),
                diffuse: current.map_or(m.diffuse, |s| s.diffuse),
                specular: current.map_or(m.specular, |s| s.specular),
                emissive: current.map_or(m.emissive, |s| s.emissive),
                specular_exponent: current.map_or(m.specular_exponent, |s| s.specular_exponent),
                alpha: current.map_or(m.alpha, |s| s.alpha),
                diffuse_texture: m.diffuse_texture.clone(),
                specular_texture: m.specular_texture.clone(),
                has_opacity_texture: m.opacity_texture.is_some(),
            }
        })
        .collect();
    let (sphere, indices) = lab_render::light_sphere::unit_sphere(16, 8);
    reference::View {
        camera: orbit(camera.yaw_deg, camera.pitch_deg, camera.distance),
        light: orbit(light.yaw_deg, light.pitch_deg, light.distance),
        light_colour_and_intensity: light.colour_and_intensity,
        ambient_colour_and_intensity: settings.ambient_colour_and_intensity,
        materials,
        environment: lab_scene::assets::environment_folder(&settings.environment),
        marker: (sphere.iter().map(|v| v.position).collect(), indices),
        planes: camera.planes(data.centre(), data.radius()),
    }
}

fn reference_model<'a>(
    data: &'a ObjData,
    chunks: &'a [reference::input::Chunk],
) -> reference::Model<'a> {
    reference::Model {
        vertices: &data.vertices,
        indices: &data.indices,
        chunks,
        aabb_min: data.aabb_min,
        aabb_max: data.aabb_max,
    }
}

/// The reference scene of `data` under `settings` at `width`×`height`, its textures not
/// yet loaded.
pub fn reference_scene(
    data: &ObjData,
    settings: &Settings,
    width: u32,
    height: u32,
) -> reference::Scene {
    let chunks = reference_chunks(data);
    let model = reference_model(data, &chunks);
    reference::Scene::geometry(&model, &reference_view(data, settings), width, height, None)
}

/// As [`reference_scene`], with every texture loaded, for a whole reference frame; and
/// optionally another normal matrix (to show that a wrong one fails).
pub fn reference_frame_scene(
    data: &ObjData,
    settings: &Settings,
    [width, height]: [u32; 2],
    normal_transform: Option<glam::DMat3>,
) -> Result<reference::Scene> {
    let chunks = reference_chunks(data);
    let model = reference_model(data, &chunks);
    let view = reference_view(data, settings);
    reference::Scene::with_normal_transform(&model, &view, width, height, normal_transform)
}

/// One pixel: the reference's terms there and what the GPU drew.
#[derive(Clone, Debug)]
pub struct Probe {
    pub reference: PixelProbe,
    /// The current shader's output, linear, from a float target.
    pub gpu: [f32; 4],
    /// The 8-bit sRGB code the screen (and a screenshot) has there.
    pub screen: [u8; 3],
}

/// Checks that pixel (`x`, `y`), origin top-left, lies in a `width`×`height` image.
pub fn check_pixel([x, y]: [u32; 2], [width, height]: [u32; 2]) -> Result<()> {
    if x >= width || y >= height {
        bail!(
            "--probe {x},{y} is outside the {width}x{height} image: X goes from 0 to {} and Y \
             from 0 to {} (origin top-left; --size sets the image's size)",
            width - 1,
            height - 1
        );
    }
    Ok(())
}

/// The reference's terms of step `step` at pixel (`x`, `y`) of a `size` frame of `data`
/// under `settings`, loading through `cache` only what that pixel needs.
pub fn reference_of(
    data: &ObjData,
    settings: &Settings,
    step: usize,
    size: [u32; 2],
    [x, y]: [u32; 2],
    cache: &mut TextureCache,
) -> Result<PixelProbe> {
    let [width, height] = size;
    check_pixel([x, y], size)?;
    let mut scene = reference_scene(data, settings, width, height);
    reference::probe(&mut scene, step, reference::Formulas::Guarded, x, y, cache)
}

/// [`reference_of`] the lab's current frame at `size`.
pub fn reference_at(
    lab: &Lab,
    size: [u32; 2],
    pixel: [u32; 2],
    cache: &mut TextureCache,
) -> Result<PixelProbe> {
    let step = lab.step.number() as usize;
    reference_of(&lab.model.data, &lab.settings, step, size, pixel, cache)
}

/// What the GPU draws at pixel (`x`, `y`) (origin top-left) of a frame at `size`: the
/// float output and the sRGB code, each shading that pixel only. The default
/// framebuffer is bound after.
pub fn gpu_at(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    size: [u32; 2],
    [x, y]: [u32; 2],
) -> Result<([f32; 4], [u8; 3])> {
    let [width, height] = size;
    check_pixel([x, y], [width, height])?;
    let gl_pixel = [x as i32, (height - 1 - y) as i32];
    let mut read = |format| -> Result<RenderTarget> {
        let target = RenderTarget::new(gl, width, height, format)?;
        target.bind(gl);
        lab.render_pixel(gl, target.viewport(), gl_pixel);
        Ok(target)
    };
    let one = [gl_pixel[0] as u32, gl_pixel[1] as u32, 1, 1];
    let _float = read(TargetFormat::Float32)?;
    let gpu = lab_render::headless::read_rgba32f(gl, one)[0];
    let _srgb = read(TargetFormat::Srgb8)?;
    let codes = lab_render::headless::read_rgb8(gl, one);
    // SAFETY: binds the default framebuffer again, which always exists.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    let p = codes.get_pixel(0, 0);
    Ok((gpu, [p[0], p[1], p[2]]))
}

/// `--probe X,Y`: the pixel's terms and the GPU's values, one a line.
pub fn probe(gl: &Arc<glow::Context>, lab: &mut Lab, pixel: [u32; 2]) -> Result<Probe> {
    let size = lab.settings.size;
    let reference = reference_at(lab, size, pixel, &mut TextureCache::default())?;
    let (gpu, screen) = gpu_at(gl, lab, size, pixel)?;
    Ok(Probe {
        reference,
        gpu,
        screen,
    })
}

/// How many 8-bit codes the screen is from the reference's colour (from the range
/// texture filtering allows), the largest over the channels.
pub fn codes_off(range: [DVec3; 2], screen: [u8; 3]) -> u8 {
    (0..3)
        .map(|k| {
            let (low, high) = (srgb_code(range[0][k]), srgb_code(range[1][k]));
            let s = screen[k];
            s.saturating_sub(high.max(low))
                .max(low.min(high).saturating_sub(s))
        })
        .max()
        .unwrap_or(0)
}

/// How the GPU's value at a pixel stands against the reference's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Difference {
    /// A transparent surface: blended with what is behind it, not compared.
    Blended,
    /// The screen is this many codes from the reference (the largest channel).
    Codes(u8),
    /// The screen is not the reference's surface but, within the check's tolerance, what
    /// [`PixelProbe::others`] says may show there instead (named here): the pixel's
    /// centre is on an edge, and which side the GPU draws the reference cannot say.
    OtherSide(String),
}

/// The light marker's one colour.
const MARKER_COLOUR: DVec3 = DVec3::new(1.0, 1.0, 0.0);

/// How many codes the screen is from what `seen` shows; `None` for a blended surface.
fn codes_off_seen(seen: &Seen, screen: [u8; 3]) -> Option<u8> {
    let one = |c: DVec3| codes_off([c; 2], screen);
    match seen {
        Seen::Nothing => Some(one(reference::input::CLEAR_COLOUR.as_dvec3())),
        Seen::LightMarker => Some(one(MARKER_COLOUR)),
        Seen::Surface(s) if s.transparent => None,
        Seen::Surface(s) => Some(codes_off(s.range, screen)),
    }
}

/// What a pixel shows, in words.
pub fn seen_name(seen: &Seen) -> String {
    match seen {
        Seen::Nothing => "the background".into(),
        Seen::LightMarker => "the light marker".into(),
        Seen::Surface(s) => format!("{} (triangle {})", s.material, s.triangle),
    }
}

/// How the screen's code `screen` stands against the reference at its pixel: the codes
/// off for a surface, or that the GPU drew what may show there instead; `None` where
/// the reference sees the background or the light marker and so does the GPU.
pub fn difference(r: &PixelProbe, screen: [u8; 3]) -> Option<Difference> {
    let max = crate::exercise::references::MAX_CODES;
    let off = codes_off_seen(&r.seen, screen);
    if off.is_some_and(|off| off > max) {
        let other =
            (r.others.iter()).find(|o| codes_off_seen(o, screen).is_none_or(|off| off <= max));
        if let Some(other) = other {
            return Some(Difference::OtherSide(seen_name(other)));
        }
    }
    match (&r.seen, off) {
        (Seen::Surface(_), None) => Some(Difference::Blended),
        (Seen::Surface(_), Some(off)) => Some(Difference::Codes(off)),
        _ => None,
    }
}

impl fmt::Display for Probe {
    /// One quantity a line, `name = value`, in the shader's order: a stable format.
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let mut out = probe_lines(&self.reference);
        let r = &self.reference;
        let g = self.gpu;
        writeln!(
            out,
            "gpu = ({:.4}, {:.4}, {:.4}, {:.4})",
            g[0], g[1], g[2], g[3]
        )?;
        let [sr, sg, sb] = self.screen;
        writeln!(out, "screen = ({sr}, {sg}, {sb})")?;
        let max = crate::exercise::references::MAX_CODES;
        match difference(r, self.screen) {
            None => {}
            Some(Difference::Blended) => writeln!(
                out,
                "difference = not compared (transparent: blended with what is behind)"
            )?,
            Some(Difference::Codes(off)) => {
                let verdict = match off > max {
                    true => " (over the check's tolerance)",
                    false => "",
                };
                writeln!(out, "difference = {off} codes of {max} allowed{verdict}")?;
            }
            Some(Difference::OtherSide(drawn)) => writeln!(
                out,
                "difference = cannot say: the pixel's centre is on an edge, and the GPU drew \
                 {drawn} here instead of {}, which GL allows; the screen is within {max} \
                 codes of the reference's value for {drawn}",
                seen_name(&r.seen)
            )?,
        }
        f.write_str(&out)
    }
}
