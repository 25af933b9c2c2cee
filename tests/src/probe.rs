//! Runs a shader stage on the GPU for chosen inputs, one fragment per case, and reads
//! back exact floats: a step's real fragment shader behind a vertex shader of ours
//! that hands it the case's `VertexData`, or the lab's real vertex shader behind a
//! fragment shader of ours that writes out what it received.
//!
//! Each case is one point drawn at the centre of its own pixel of an N×1 RGBA32F
//! target. A point's attributes are not interpolated, so the fragment shader sees
//! exactly the case's values, and all its derivatives are zero (texture lookups are
//! bilinear on level 0).

use std::path::Path;
use std::sync::Arc;

use anyhow::{anyhow, bail, Result};
use common::glam::{Mat3, Mat4, Vec3, Vec4};
use common::glow::{self, HasContext};
use lab_render::gl_name::GlName;
use lab_render::headless::{RenderTarget, TargetFormat};
use lab_render::model::{TU_DIFFUSE, TU_ENV_MAP, TU_SPECULAR};
use lab_render::shader::{build_program, read_source, Program};

pub use crate::reference::fragment::FragmentCase;

/// Our vertex shader for the fragment probe: the case's fragment inputs as uniforms.
const CASE_VERTEX_SHADER: &str = "#version 330
uniform vec3 probe_viewSpaceNormal;
uniform vec3 probe_viewSpacePosition;
uniform vec2 probe_texCoord;
// clip-space x of the centre of the case's pixel
uniform float probe_x;

out VertexData
{
    vec3 v2f_viewSpaceNormal;
    vec3 v2f_viewSpacePosition;
    vec2 v2f_texCoord;
};

void main()
{
    gl_Position = vec4(probe_x, 0.0, 0.0, 1.0);
    v2f_viewSpaceNormal = probe_viewSpaceNormal;
    v2f_viewSpacePosition = probe_viewSpacePosition;
    v2f_texCoord = probe_texCoord;
}
";

/// Our fragment shader for the vertex probe: writes out the view-space normal
/// (`probe_output` 0) or position (1) the vertex shader produced.
const CAPTURE_FRAGMENT_SHADER: &str = "#version 330
in VertexData
{
    vec3 v2f_viewSpaceNormal;
    vec3 v2f_viewSpacePosition;
    vec2 v2f_texCoord;
};
uniform int probe_output;
out vec4 fragmentColor;

void main()
{
    fragmentColor = vec4(probe_output == 0 ? v2f_viewSpaceNormal : v2f_viewSpacePosition, 1.0);
}
";

/// The textures a fragment probe binds where the Lab would bind a material's.
/// They are deleted with it.
#[derive(Debug)]
pub struct ProbeTextures {
    pub diffuse: GlName<glow::Texture>,
    pub specular: GlName<glow::Texture>,
    pub environment: GlName<glow::Texture>,
    /// `viewToWorldRotationTransform`
    pub view_to_world: Mat3,
}

/// Clip-space x of the centre of pixel `index` of a `count`-pixel row.
fn pixel_centre_x(index: usize, count: usize) -> f32 {
    ((index as f32 + 0.5) / count as f32) * 2.0 - 1.0
}

/// Draws one point per case with `program` into a new N×1 float target, after
/// `set_case` has set the case's uniforms; returns the pixels, NaN where no fragment
/// was written.
fn draw_points(
    gl: &Arc<glow::Context>,
    program: &mut Program,
    count: usize,
    mut set_case: impl FnMut(&mut Program, usize),
) -> Result<Vec<[f32; 4]>> {
    let target = RenderTarget::new(gl, count as u32, 1, TargetFormat::Float32)?;
    // SAFETY: GL calls on the current context, on a target and vertex array made here
    // and deleted after their last use; one point a draw, with no attribute arrays.
    let pixels = unsafe {
        target.bind(gl);
        gl.viewport(0, 0, count as i32, 1);
        gl.disable(glow::DEPTH_TEST);
        gl.disable(glow::CULL_FACE);
        gl.disable(glow::BLEND);
        gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
        gl.clear_color(f32::NAN, f32::NAN, f32::NAN, f32::NAN);
        gl.clear(glow::COLOR_BUFFER_BIT);
        let vertex_array = gl.create_vertex_array().map_err(|e| anyhow!(e))?;
        gl.bind_vertex_array(Some(vertex_array));
        gl.use_program(Some(*program.program));
        for index in 0..count {
            set_case(program, index);
            gl.draw_arrays(glow::POINTS, 0, 1);
        }
        gl.finish();
        gl.use_program(None);
        gl.bind_vertex_array(None);
        gl.delete_vertex_array(vertex_array);
        target.read_rgba32f(gl)
    };
    Ok(pixels)
}

/// Runs `fragment_shader` (a step's file) once per case; returns each case's RGBA.
pub fn run_fragment_shader(
    gl: &Arc<glow::Context>,
    fragment_shader: &Path,
    cases: &[FragmentCase],
    textures: &ProbeTextures,
) -> Result<Vec<[f32; 4]>> {
    let source = read_source(fragment_shader)?;
    let vertex = (Path::new("probe_vertex.glsl"), CASE_VERTEX_SHADER);
    let mut program = build_program(gl, vertex, (fragment_shader, &source))?;
    let units = [
        (TU_DIFFUSE, glow::TEXTURE_2D, *textures.diffuse),
        (TU_SPECULAR, glow::TEXTURE_2D, *textures.specular),
        (TU_ENV_MAP, glow::TEXTURE_CUBE_MAP, *textures.environment),
    ];
    for (unit, target, texture) in units {
        lab_render::model::bind_texture(gl, unit, target, texture);
    }
    let result = draw_points(gl, &mut program, cases.len(), |p, index| {
        let c = &cases[index];
        p.set_uniform(gl, "probe_x", pixel_centre_x(index, cases.len()));
        p.set_uniform(gl, "probe_viewSpaceNormal", c.view_space_normal);
        p.set_uniform(gl, "probe_viewSpacePosition", c.view_space_position);
        p.set_uniform(gl, "probe_texCoord", c.tex_coord);
        p.set_uniform(gl, "viewSpaceLightPosition", c.view_space_light_position);
        p.set_uniform(gl, "lightColourAndIntensity", c.light_colour_and_intensity);
        p.set_uniform(
            gl,
            "ambientLightColourAndIntensity",
            c.ambient_colour_and_intensity,
        );
        p.set_uniform(gl, "material_diffuse_color", c.material_diffuse);
        p.set_uniform(gl, "material_specular_color", c.material_specular);
        p.set_uniform(gl, "material_emissive_color", c.material_emissive);
        p.set_uniform(
            gl,
            "material_specular_exponent",
            c.material_specular_exponent,
        );
        p.set_uniform(gl, "material_alpha", c.material_alpha);
        p.set_uniform(gl, "diffuse_texture", TU_DIFFUSE as i32);
        p.set_uniform(gl, "specular_texture", TU_SPECULAR as i32);
        p.set_uniform(gl, "environmentCubeTexture", TU_ENV_MAP as i32);
        p.set_uniform(gl, "viewToWorldRotationTransform", textures.view_to_world);
    });
    let pixels = result?;
    if let Some(index) = pixels.iter().position(|p| p[3].is_nan()) {
        bail!("probe case {index} wrote no fragment");
    }
    Ok(pixels)
}

/// One vertex through a vertex shader: its model-space attributes and the transforms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VertexCase {
    pub position: Vec3,
    pub normal: Vec3,
    pub model_to_view: Mat4,
    pub model_to_view_normal: Mat3,
}

/// What the vertex shader handed on for each case: (view-space normal, position).
pub fn run_vertex_shader(
    gl: &Arc<glow::Context>,
    vertex_shader: &Path,
    cases: &[VertexCase],
) -> Result<Vec<(Vec3, Vec3)>> {
    let source = read_source(vertex_shader)?;
    let fragment = (Path::new("probe_capture.glsl"), CAPTURE_FRAGMENT_SHADER);
    let mut program = build_program(gl, (vertex_shader, &source), fragment)?;
    let mut outputs = Vec::new();
    for output in [0, 1] {
        let pixels = draw_points(gl, &mut program, cases.len(), |p, index| {
            let c = &cases[index];
            // Every position lands on the centre of the case's pixel.
            let x = pixel_centre_x(index, cases.len());
            let to_pixel = Mat4::from_cols(
                Vec4::ZERO,
                Vec4::ZERO,
                Vec4::ZERO,
                Vec4::new(x, 0.0, 0.0, 1.0),
            );
            p.set_uniform(gl, "probe_output", output);
            p.set_uniform(gl, "modelToClipTransform", to_pixel);
            p.set_uniform(gl, "modelToViewTransform", c.model_to_view);
            p.set_uniform(gl, "modelToViewNormalTransform", c.model_to_view_normal);
            // SAFETY: current values of attributes 0 to 2, which every GL 3.3 context has.
            unsafe {
                // No attribute arrays: the attributes take these current values.
                let (v, n) = (c.position, c.normal);
                gl.vertex_attrib_3_f32(0, v.x, v.y, v.z);
                gl.vertex_attrib_3_f32(1, n.x, n.y, n.z);
                gl.vertex_attrib_2_f32(2, 0.0, 0.0);
            }
        });
        outputs.push(pixels);
    }
    let (normals, positions) = (outputs.remove(0)?, outputs.remove(0)?);
    Ok(normals
        .iter()
        .zip(&positions)
        .map(|(n, p)| (Vec3::new(n[0], n[1], n[2]), Vec3::new(p[0], p[1], p[2])))
        .collect())
}
