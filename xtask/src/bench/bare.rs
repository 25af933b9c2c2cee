//! The bare loop: the GL calls `Lab::render` makes for a frame, with every argument
//! worked out once beforehand, so a frame costs the driver's work and nothing else.
//! It uses the lab's own program, vertex array and textures; only the light sphere's
//! tiny program is rebuilt here (the lab keeps it private) from the same source.

use std::sync::Arc;

use anyhow::{anyhow, Result};
use common::glam::{Mat4, Vec3};
use common::glow::{self, HasContext};
use lab_render::gl_name::GlName;
use lab_render::light_sphere::unit_sphere;
use lab_render::light_sphere::{FRAGMENT_SHADER, VERTEX_SHADER};
use lab_render::model::{upload_mesh, Mesh};
use lab_render::shader::build_program;
use lab_render::Lab;
use lab_scene::settings::{self, MaterialSettings, CLEAR_COLOUR};

/// A uniform's location and value, read back from the program after a real frame.
enum Value {
    Int(i32),
    Floats(u32, Vec<f32>),
}

struct Uniform {
    location: glow::UniformLocation,
    value: Value,
}

struct Draw {
    transparent: bool,
    material: Vec<Uniform>,
    textures: [(u32, glow::Texture); 4],
    first_index: i32,
    count: i32,
}

pub struct BareFrame {
    viewport: [i32; 4],
    program: glow::Program,
    frame_uniforms: Vec<Uniform>,
    environment_map: Option<glow::Texture>,
    vertex_array: glow::VertexArray,
    draws: Vec<Draw>,
    light: Light,
}

/// The light sphere: its own program, mesh and two uniforms.
/// Its program and mesh are deleted with it.
struct Light {
    program: GlName<glow::Program>,
    mesh: Mesh,
    index_count: i32,
    matrix: Uniform,
    colour: Uniform,
}

const MATERIAL_UNIFORMS: [&str; 5] = [
    "material_diffuse_color",
    "material_specular_color",
    "material_emissive_color",
    "material_specular_exponent",
    "material_alpha",
];

impl BareFrame {
    /// Call after `lab.render` has drawn a frame at `viewport`, so the program holds the
    /// frame's uniform values. `gl` is the lab's context, current on this thread, as for
    /// every call here.
    pub fn new(gl: &Arc<glow::Context>, lab: &Lab, viewport: [i32; 4]) -> Result<BareFrame> {
        let program = *lab.program.program;
        let environment_map = lab
            .program
            .is_active("environmentCubeTexture")
            .then_some(lab.environment.texture());
        Ok(BareFrame {
            viewport,
            program,
            frame_uniforms: frame_uniforms(gl, program),
            environment_map,
            vertex_array: *lab.model.mesh.vertex_array,
            draws: draws(gl, lab),
            light: Light::new(gl, lab, viewport)?,
        })
    }

    /// The frame: the same state, uniforms, binds and draws as `Lab::render`, in order.
    pub fn draw(&self, gl: &Arc<glow::Context>) {
        let [x, y, width, height] = self.viewport;
        // SAFETY: state calls on the current context; `program` is its linked program.
        unsafe {
            gl.enable(glow::FRAMEBUFFER_SRGB);
            gl.viewport(x, y, width, height);
            gl.enable(glow::SCISSOR_TEST);
            gl.scissor(x, y, width, height);
            gl.clear_color(CLEAR_COLOUR.x, CLEAR_COLOUR.y, CLEAR_COLOUR.z, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            gl.disable(glow::SCISSOR_TEST);
            gl.enable(glow::DEPTH_TEST);
            gl.depth_func(glow::LEQUAL);
            gl.enable(glow::CULL_FACE);
            gl.cull_face(glow::BACK);
            gl.use_program(Some(self.program));
        }
        for uniform in &self.frame_uniforms {
            apply(gl, uniform);
        }
        if let Some(texture) = self.environment_map {
            // SAFETY: the lab's cube map, alive as long as the lab this frame was read from.
            unsafe {
                gl.active_texture(glow::TEXTURE4);
                gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(texture));
            }
        }
        // SAFETY: the lab's vertex array, on the context it was made in.
        unsafe { gl.bind_vertex_array(Some(self.vertex_array)) };
        let mut blending = false;
        for draw in &self.draws {
            if draw.transparent && !blending {
                blending = true;
                enable_blending(gl);
            }
            for uniform in &draw.material {
                apply(gl, uniform);
            }
            let (count, first) = (draw.count, draw.first_index);
            // SAFETY: the lab's textures; the range is a chunk of the bound index buffer.
            unsafe {
                for (unit, texture) in draw.textures {
                    gl.active_texture(glow::TEXTURE0 + unit);
                    gl.bind_texture(glow::TEXTURE_2D, Some(texture));
                }
                gl.draw_elements(glow::TRIANGLES, count, glow::UNSIGNED_INT, first);
            }
        }
        if !blending {
            // Model::draw turns blending on for its second pass even when it is empty.
            enable_blending(gl);
        }
        self.light.draw(gl);
    }
}

/// The program's uniforms as the frame left them, but the material's (set per draw).
fn frame_uniforms(gl: &Arc<glow::Context>, program: glow::Program) -> Vec<Uniform> {
    // SAFETY: a query of the linked program on the current context.
    let count = unsafe { gl.get_active_uniforms(program) };
    let mut uniforms = Vec::new();
    for index in 0..count {
        // SAFETY: as above, with an index below the program's count.
        let Some(active) = (unsafe { gl.get_active_uniform(program, index) }) else {
            continue;
        };
        if MATERIAL_UNIFORMS.contains(&active.name.as_str()) {
            continue; // set per chunk
        }
        if let Some(uniform) = read_uniform(gl, program, &active.name, active.utype) {
            uniforms.push(uniform);
        }
    }
    uniforms
}

/// A draw per chunk of the model, the opaque ones first, each with its material's
/// uniforms and textures.
fn draws(gl: &Arc<glow::Context>, lab: &Lab) -> Vec<Draw> {
    let program = *lab.program.program;
    let data = &lab.model.data;
    let mut draws = Vec::new();
    for transparent in [false, true] {
        for chunk in &data.chunks {
            let source = &data.materials[chunk.material];
            let current = (lab.settings.materials.get(&source.name).cloned())
                .unwrap_or_else(|| MaterialSettings::from(source));
            let is_transparent = current.alpha < 1.0 || source.opacity_texture.is_some();
            if is_transparent != transparent {
                continue;
            }
            let d = current.diffuse.to_array().to_vec();
            let s = current.specular.to_array().to_vec();
            let e = current.emissive.to_array().to_vec();
            let values = [
                Value::Floats(glow::FLOAT_VEC3, d),
                Value::Floats(glow::FLOAT_VEC3, s),
                Value::Floats(glow::FLOAT_VEC3, e),
                Value::Floats(glow::FLOAT, vec![current.specular_exponent]),
                Value::Floats(glow::FLOAT, vec![current.alpha]),
            ];
            let mut material = Vec::new();
            for (name, value) in MATERIAL_UNIFORMS.iter().zip(values) {
                // SAFETY: a query of the linked program on the current context.
                if let Some(location) = unsafe { gl.get_uniform_location(program, name) } {
                    material.push(Uniform { location, value });
                }
            }
            let maps = lab.model.textures_of(chunk.material);
            let map = |name: &str| maps.iter().find(|(n, _)| *n == name).unwrap().1;
            draws.push(Draw {
                transparent,
                material,
                // Units as Model::bind_material: diffuse 0, opacity 1, specular 2, normal 3.
                textures: [
                    (0, map("diffuse")),
                    (1, map("opacity")),
                    (2, map("specular")),
                    (3, map("normal")),
                ],
                first_index: (chunk.first_index * 4) as i32,
                count: chunk.index_count as i32,
            });
        }
    }
    draws
}

impl Light {
    /// The light sphere, as LightSphere::draw places it.
    fn new(gl: &Arc<glow::Context>, lab: &Lab, viewport: [i32; 4]) -> Result<Light> {
        let light = build_program(
            gl,
            ("light_sphere.vert".as_ref(), VERTEX_SHADER),
            ("light_sphere.frag".as_ref(), FRAGMENT_SHADER),
        )?;
        let program = light.program;
        let (vertices, indices) = unit_sphere(16, 8);
        let centre = lab.model.centre();
        let world_to_view = lab.settings.camera.world_to_view(centre);
        let to_centre = (lab.settings.camera.position() - centre).length();
        let planes = settings::near_far(lab.model.radius(), to_centre);
        let aspect = viewport[2] as f32 / viewport[3] as f32;
        let view_to_clip = settings::view_to_clip_between(aspect, planes);
        let model_to_world = Mat4::from_translation(lab.settings.light.position(centre))
            * Mat4::from_scale(Vec3::splat(0.03 * lab.model.radius()));
        let matrix = view_to_clip * world_to_view * model_to_world;
        let location = |name| {
            // SAFETY: a query of the program just linked, on the current context.
            unsafe { gl.get_uniform_location(*program, name) }.ok_or_else(|| anyhow!("no {name}"))
        };
        let matrix = Uniform {
            location: location("modelToClipTransform")?,
            value: Value::Floats(glow::FLOAT_MAT4, matrix.to_cols_array().to_vec()),
        };
        let colour = Uniform {
            location: location("colour")?,
            value: Value::Floats(glow::FLOAT_VEC4, vec![1.0, 1.0, 0.0, 1.0]),
        };
        let mesh = upload_mesh(gl, &vertices, &indices)?;
        Ok(Light {
            program,
            mesh,
            index_count: indices.len() as i32,
            matrix,
            colour,
        })
    }

    /// The sphere, after the model, with blending off.
    fn draw(&self, gl: &Arc<glow::Context>) {
        // SAFETY: the light's program, made on the current context.
        unsafe {
            gl.disable(glow::BLEND);
            gl.bind_vertex_array(None);
            gl.use_program(Some(*self.program));
        }
        apply(gl, &self.matrix);
        apply(gl, &self.colour);
        // SAFETY: the light's vertex array; `index_count` indices are in its buffer.
        unsafe {
            gl.bind_vertex_array(Some(*self.mesh.vertex_array));
            gl.draw_elements(glow::TRIANGLES, self.index_count, glow::UNSIGNED_INT, 0);
            gl.bind_vertex_array(None);
            gl.use_program(None);
        }
    }
}

fn enable_blending(gl: &Arc<glow::Context>) {
    // SAFETY: state calls on the current context.
    unsafe {
        gl.enable(glow::BLEND);
        gl.blend_func(glow::SRC_ALPHA, glow::ONE_MINUS_SRC_ALPHA);
    }
}
fn read_uniform(
    gl: &Arc<glow::Context>,
    program: glow::Program,
    name: &str,
    kind: u32,
) -> Option<Uniform> {
    // SAFETY: a query of the linked program on the current context.
    let location = unsafe { gl.get_uniform_location(program, name) }?;
    let floats = match kind {
        glow::FLOAT => 1,
        glow::FLOAT_VEC2 => 2,
        glow::FLOAT_VEC3 => 3,
        glow::FLOAT_VEC4 => 4,
        glow::FLOAT_MAT3 => 9,
        glow::FLOAT_MAT4 => 16,
        _ => 0, // int, bool and samplers
    };
    let value = if floats == 0 {
        let mut v = [0i32];
        // SAFETY: one int's room for an int, bool or sampler uniform of the program.
        unsafe { gl.get_uniform_i32(program, &location, &mut v) };
        Value::Int(v[0])
    } else {
        let mut v = vec![0f32; floats];
        // SAFETY: `v` holds exactly the uniform's floats, by its type.
        unsafe { gl.get_uniform_f32(program, &location, &mut v) };
        Value::Floats(kind, v)
    };
    Some(Uniform { location, value })
}

fn apply(gl: &Arc<glow::Context>, uniform: &Uniform) {
    let location = Some(&uniform.location);
    // SAFETY: a location of the program in use; each value has its type's length.
    unsafe {
        match &uniform.value {
            Value::Int(v) => gl.uniform_1_i32(location, *v),
            Value::Floats(kind, v) => match *kind {
                glow::FLOAT => gl.uniform_1_f32(location, v[0]),
                glow::FLOAT_VEC2 => gl.uniform_2_f32(location, v[0], v[1]),
                glow::FLOAT_VEC3 => gl.uniform_3_f32(location, v[0], v[1], v[2]),
                glow::FLOAT_VEC4 => gl.uniform_4_f32(location, v[0], v[1], v[2], v[3]),
                glow::FLOAT_MAT3 => gl.uniform_matrix_3_f32_slice(location, false, v),
                _ => gl.uniform_matrix_4_f32_slice(location, false, v),
            },
        }
    }
}
