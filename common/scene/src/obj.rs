//! OBJ/MTL loading on the CPU (no GL): one chunk per material, polygons triangulated,
//! smooth normals where the file has none, the defaults of the lab's ObjModel.

mod check;
mod map_options;
mod mtl;
mod read;
mod viewable;

use mtl::Materials;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use glam::{Vec2, Vec3};

use crate::files;

pub(crate) use check::logical_lines;
use kernels::obj::Mesh;
/// One vertex as uploaded: position, normal, texture coordinate.
pub use kernels::obj::Vertex;
use viewable::{check_size, placement_warnings, rescale_normals};
pub use viewable::{LARGEST_MODEL, SMALLEST_MODEL};

/// A material as the lab's shaders see it (MTL `Kd Ks Ke Ka Ns d` and texture maps).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    pub diffuse: Vec3,
    pub specular: Vec3,
    pub emissive: Vec3,
    pub ambient: Vec3,
    pub specular_exponent: f32,
    /// Opacity, `d` in MTL.
    pub alpha: f32,
    pub diffuse_texture: Option<PathBuf>,
    pub specular_texture: Option<PathBuf>,
    pub normal_texture: Option<PathBuf>,
    pub opacity_texture: Option<PathBuf>,
}

impl Material {
    /// The lab ObjModel's defaults for anything the MTL file leaves out.
    pub fn with_defaults(name: &str) -> Material {
        Material {
            name: name.to_string(),
            diffuse: Vec3::splat(0.5),
            specular: Vec3::splat(0.5),
            emissive: Vec3::ZERO,
            ambient: Vec3::splat(0.5),
            specular_exponent: 22.0,
            alpha: 1.0,
            diffuse_texture: None,
            specular_texture: None,
            normal_texture: None,
            opacity_texture: None,
        }
    }

    /// Drawn after the opaque chunks, with blending.
    pub fn is_transparent(&self) -> bool {
        self.is_transparent_at(self.alpha)
    }

    /// The same with `alpha` as edited in the panel: below 1, or an opacity map.
    pub fn is_transparent_at(&self, alpha: f32) -> bool {
        alpha < 1.0 || self.opacity_texture.is_some()
    }
}

/// A run of triangles that share one material.
#[derive(Clone, Debug, PartialEq)]
pub struct Chunk {
    pub material: usize,
    /// Offset into `ObjData::indices`, in indices.
    pub first_index: usize,
    pub index_count: usize,
}

/// A loaded OBJ, ready to upload.
#[derive(Clone, Debug)]
pub struct ObjData {
    pub path: PathBuf,
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
    pub chunks: Vec<Chunk>,
    pub materials: Vec<Material>,
    pub aabb_min: Vec3,
    pub aabb_max: Vec3,
    /// Problems that did not stop the load (a missing `.mtl`, say), for the user.
    pub warnings: Vec<String>,
}

impl ObjData {
    pub fn centre(&self) -> Vec3 {
        (self.aabb_min + self.aabb_max) * 0.5
    }

    /// The model's size, see [`bounding_radius`].
    pub fn radius(&self) -> f32 {
        bounding_radius(self.aabb_min, self.aabb_max)
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

/// Half the bounding box's diagonal: the model's size, for the camera's and light's
/// default distances and the light sphere's radius.
pub fn bounding_radius(aabb_min: Vec3, aabb_max: Vec3) -> f32 {
    (aabb_max - aabb_min).length() * 0.5
}

/// How far the camera starts from the centre of a model of this radius: the original
/// program's 3.1 radii.
pub fn start_distance(radius: f32) -> f32 {
    3.1 * radius
}

/// Loads an OBJ file and its materials. A missing model is an error naming the path;
/// a missing `.mtl` is a warning and the default material; a line that cannot be read
/// is an error naming the file and line ([`read`]).
pub fn load_obj(path: &Path) -> Result<ObjData> {
    check_exists(path)?;
    assemble(path, read::parse(path)?)
}

fn check_exists(path: &Path) -> Result<()> {
    if !path.exists() {
        bail!(
            "model not found: {} (give an .obj file with --model)",
            path.display()
        );
    }
    files::open(path, files::Kind::Model).map(|_| ())
}

/// A parsed file: meshes (a new one at each `o`, `g` or change of material) whose
/// vertices are the distinct corners in order of first use.
struct Parsed {
    /// Every mesh's vertices, one mesh after the other.
    vertices: Vec<Vertex>,
    meshes: Vec<Mesh>,
    materials: Vec<tobj::Material>,
    /// What the reader found wrong but could read past, for the user.
    warnings: Vec<String>,
}

/// Smooth normals where a mesh has none, a chunk per material, the bounding box.
fn assemble(path: &Path, parsed: Parsed) -> Result<ObjData> {
    let Parsed {
        mut vertices,
        mut meshes,
        materials,
        mut warnings,
    } = parsed;
    let folder = path.parent().unwrap_or(Path::new("."));
    let transforms: Vec<Option<[f32; 4]>> = materials.iter().map(tex_coord_transform).collect();
    let mut materials: Vec<Material> = materials
        .iter()
        .map(|m| convert_material(m, folder))
        .collect();
    // Triangles with no (or an unknown) material get the defaults, as the lab's loader.
    let default_material = materials.len();
    materials.push(Material::with_defaults("default"));

    for vertex in &mut vertices {
        if !vertex.tex_coord.is_finite() {
            vertex.tex_coord = Vec2::ZERO; // the reader warned, naming the line
        }
    }
    let rescaled = prepare_meshes(&mut vertices, &mut meshes, &transforms, default_material);
    if meshes.iter().all(|m| m.indices.is_empty()) {
        bail!("model {} has no triangles", path.display());
    }
    if rescaled > 0 {
        warnings.push(format!(
            "warning: {}: {rescaled} normal{} (`vn`) too short or too long to light \
             were scaled to length 1",
            path.display(),
            if rescaled == 1 { "" } else { "s" }
        ));
    }
    let (chunks, indices) = chunks_by_material(&mut meshes, materials.len());
    if !chunks.iter().any(|c| c.material == default_material) {
        materials.pop(); // every triangle has a material of its own: no "default" to edit
    }
    // The box of what is drawn: a vertex no triangle uses (or a non-finite one) is not.
    let (aabb_min, aabb_max) = vertices.iter().filter(|v| v.position.is_finite()).fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), v| (lo.min(v.position), hi.max(v.position)),
    );
    check_size(path, aabb_min, aabb_max)?;
    warnings.extend(placement_warnings(
        path, &vertices, &indices, aabb_min, aabb_max,
    ));
    Ok(ObjData {
        path: path.to_path_buf(),
        vertices,
        indices,
        chunks,
        materials,
        aabb_min,
        aabb_max,
        warnings,
    })
}

/// Makes each mesh drawable: drops triangles that cannot be drawn, gives it normals
/// of length 1, applies its map's `-s` and `-o`, and points a mesh with no (or an
/// unknown) material at the defaults. Returns how many normals were rescaled.
fn prepare_meshes(
    vertices: &mut [Vertex],
    meshes: &mut [Mesh],
    transforms: &[Option<[f32; 4]>],
    default_material: usize,
) -> usize {
    let mut rescaled = 0;
    for mesh in meshes {
        let range = mesh.first_vertex..mesh.first_vertex + mesh.vertex_count;
        drop_non_finite_triangles(&vertices[range.clone()], &mut mesh.indices);
        if !mesh.has_normals {
            smooth_normals(&mut vertices[range.clone()], &mesh.indices);
        } else {
            rescaled += rescale_normals(&mut vertices[range.clone()]);
            fill_missing_normals(&mut vertices[range.clone()], &mesh.indices);
        }
        // A map's `-s` and `-o`: the mesh's vertices are its own, so they can change.
        if let Some(Some([su, sv, ou, ov])) = mesh
            .material_id
            .map(|id| transforms.get(id).copied().flatten())
        {
            for vertex in &mut vertices[range] {
                let t = vertex.tex_coord;
                vertex.tex_coord = Vec2::new(t.x * su + ou, t.y * sv + ov);
            }
        }
        mesh.material_id = match mesh.material_id {
            Some(id) if id < default_material => Some(id),
            _ => Some(default_material),
        };
    }
    rescaled
}

/// A chunk per material in material order, each the material's meshes in file order,
/// and the index list they share.
fn chunks_by_material(meshes: &mut [Mesh], material_count: usize) -> (Vec<Chunk>, Vec<u32>) {
    let mut chunks = Vec::new();
    let mut offset = 0;
    for material in 0..material_count {
        let of_material = meshes.iter().filter(|m| m.material_id == Some(material));
        let index_count: usize = of_material.map(|m| m.indices.len()).sum();
        if index_count > 0 {
            chunks.push(Chunk {
                material,
                first_index: offset,
                index_count,
            });
            offset += index_count;
        }
    }
    let indices = match meshes {
        [only] => std::mem::take(&mut only.indices), // the usual single mesh: no copy
        _ => {
            let mut indices = Vec::with_capacity(offset);
            for chunk in &chunks {
                for mesh in meshes
                    .iter()
                    .filter(|m| m.material_id == Some(chunk.material))
                {
                    let base = mesh.first_vertex as u32;
                    indices.extend(mesh.indices.iter().map(|i| base + i));
                }
            }
            indices
        }
    };
    (chunks, indices)
}

/// A material's `map_Kd -s` and `-o` (see `mtl::sanitise`), as [su, sv, ou, ov].
fn tex_coord_transform(material: &tobj::Material) -> Option<[f32; 4]> {
    let text = material.unknown_param.get(mtl::TRANSFORM_KEY)?;
    let numbers: Vec<f32> = text
        .split_whitespace()
        .filter_map(|n| n.parse().ok())
        .collect();
    numbers.try_into().ok()
}

/// Leaves out the triangles with a corner that is not a finite position (the reader
/// warns, naming the line): one such corner would make the whole frame NaN.
fn drop_non_finite_triangles(vertices: &[Vertex], indices: &mut Vec<u32>) {
    let finite = |i: &u32| vertices[*i as usize].position.is_finite();
    if indices.iter().all(finite) {
        return;
    }
    let kept: Vec<u32> = indices
        .chunks_exact(3)
        .filter(|t| t.iter().all(finite))
        .flatten()
        .copied()
        .collect();
    *indices = kept;
}

/// Smooth normals for the vertices of a mesh with normals that have none: corners
/// without `vn` (read as 0) or with a zero or non-finite one would draw black or NaN.
fn fill_missing_normals(vertices: &mut [Vertex], indices: &[u32]) {
    let missing = |v: &Vertex| !v.normal.is_finite() || v.normal == Vec3::ZERO;
    if !vertices.iter().any(missing) {
        return;
    }
    let mut smooth = vertices.to_vec();
    smooth_normals(&mut smooth, indices);
    for (vertex, smooth) in vertices.iter_mut().zip(smooth) {
        if missing(vertex) {
            vertex.normal = smooth.normal;
        }
    }
}

/// Angle-weighted vertex normals, shared by all vertices at the same position, so that
/// a texture seam does not show as a crease and the result does not depend on how the
/// polygons were split into triangles.
pub fn smooth_normals(vertices: &mut [Vertex], indices: &[u32]) {
    let key = |p: Vec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
    let mut sums: HashMap<[u32; 3], Vec3> = HashMap::new();
    for triangle in indices.chunks_exact(3) {
        let corners = [0, 1, 2].map(|k| vertices[triangle[k] as usize].position);
        let Some(face_normal) = (corners[1] - corners[0])
            .cross(corners[2] - corners[0])
            .try_normalize()
        else {
            continue; // a degenerate triangle has no direction to give
        };
        for k in 0..3 {
            let p = corners[k];
            let angle = (corners[(k + 1) % 3] - p).angle_between(corners[(k + 2) % 3] - p);
            *sums.entry(key(p)).or_insert(Vec3::ZERO) += face_normal * angle;
        }
    }
    for vertex in vertices.iter_mut() {
        let sum = sums
            .get(&key(vertex.position))
            .copied()
            .unwrap_or(Vec3::ZERO);
        // A vertex only on degenerate triangles has no direction; pick one, never NaN.
        vertex.normal = sum.try_normalize().unwrap_or(Vec3::Y);
    }
}

fn convert_material(source: &tobj::Material, folder: &Path) -> Material {
    let mut material = Material::with_defaults(&source.name);
    let colour = |c: Option<[f32; 3]>, default: Vec3| c.map(Vec3::from).unwrap_or(default);
    material.diffuse = colour(source.diffuse, material.diffuse);
    material.specular = colour(source.specular, material.specular);
    material.emissive = colour(source.emissive, material.emissive);
    material.ambient = colour(source.ambient, material.ambient);
    material.specular_exponent = source.shininess.unwrap_or(material.specular_exponent);
    material.alpha = source.dissolve.unwrap_or(material.alpha);
    let texture = |name: &Option<String>| name.as_ref().map(|n| folder.join(n.trim()));
    material.diffuse_texture = texture(&source.diffuse_texture);
    material.specular_texture = texture(&source.specular_texture);
    material.normal_texture = texture(&source.normal_texture);
    material.opacity_texture = texture(&source.dissolve_texture);
    // A texture multiplied by a colour of 0 would be invisible: the lab's loader uses 1.
    if material.diffuse_texture.is_some() && material.diffuse == Vec3::ZERO {
        material.diffuse = Vec3::ONE;
    }
    if material.specular_texture.is_some() && material.specular == Vec3::ZERO {
        material.specular = Vec3::ONE;
    }
    material
}
