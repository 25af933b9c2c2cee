//! The lab's OBJ reader, line by line: `v` (with an optional `w` or colour), `vt`, `vn`,
//! and `f` cut into triangles ([`triangulate`]), each mesh's vertices the distinct
//! corners in order of first use. The caller reads the file, handles the other lines
//! (materials, groups, warnings) and says where a mesh ends; `lab_scene::obj` does that.

use glam::{Vec2, Vec3};

mod numbers;
mod triangulate;
use numbers::{floats, parse_f32, resolve};
pub use triangulate::{triangulate, MOST_CLIPPED_CORNERS};

/// One vertex as uploaded: position, normal, texture coordinate.
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct Vertex {
    pub position: Vec3,
    pub normal: Vec3,
    pub tex_coord: Vec2,
}

/// A mesh: a run of vertices and the triangles over them.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    pub first_vertex: usize,
    pub vertex_count: usize,
    /// Triangles, indexing the mesh's own vertices.
    pub indices: Vec<u32>,
    pub material_id: Option<usize>,
    /// Whether any corner had a normal (the others need smooth ones).
    pub has_normals: bool,
}

/// A line read, with what the caller needs to know of it.
#[derive(Debug, PartialEq)]
pub enum Line<'a> {
    /// Read here (geometry), or one without meaning for the lab (comments, `s`, …).
    Done,
    /// `o` or `g`: a new mesh from the next face on.
    Group,
    /// `mtllib`, with the rest of the line.
    MaterialLibrary(&'a str),
    /// `usemtl`, with a non-empty name.
    UseMaterial(&'a str),
    /// `v`, `vt` or `vn` (the key) read with a number that is not finite, kept for the
    /// caller to leave out or replace.
    NonFinite(&'static str),
    /// `l`: a polyline, not drawn.
    Polyline,
    /// A face read, the first in its mesh whose corners and the mesh's earlier ones
    /// differ in having a normal (those without get smooth ones).
    MixedNormals,
}

/// Calls `each` with every line of `reader` and its number (from 1), without its "\n"
/// or "\r\n" (as `BufRead::lines`) and, on the first line, without a UTF-8 byte-order
/// mark. `Ok(None)` as soon as `each` returns `None`, or a line is not UTF-8, holds a
/// CR or a NUL, or ends in a backslash: the caller then reads the file as text, which
/// warns, joins or refuses.
pub fn read_lines(
    reader: &mut dyn std::io::BufRead,
    each: &mut dyn FnMut(usize, &str) -> Option<()>,
) -> std::io::Result<Option<()>> {
    let mut line = Vec::new();
    for number in 1.. {
        line.clear();
        if reader.read_until(b'\n', &mut line)? == 0 {
            break;
        }
        let mut text = line.strip_suffix(b"\n").unwrap_or(&line);
        text = text.strip_suffix(b"\r").unwrap_or(text);
        if number == 1 {
            text = text.strip_prefix("\u{feff}".as_bytes()).unwrap_or(text);
        }
        let continued = text.trim_ascii_end().ends_with(b"\\");
        let odd = text.iter().any(|&b| b == b'\r' || b == 0);
        let Ok(text) = std::str::from_utf8(text) else {
            return Ok(None);
        };
        if odd || continued || each(number, text).is_none() {
            return Ok(None);
        }
    }
    Ok(Some(()))
}

/// One corner's indices: position, texture coordinate, normal (`MISSING` if absent).
type Corner = (u32, u32, u32);
const MISSING: u32 = u32::MAX;

/// The geometry read so far.
#[derive(Default)]
pub struct Geometry {
    positions: Vec<Vec3>,
    tex_coords: Vec<Vec2>,
    normals: Vec<Vec3>,
    pub vertices: Vec<Vertex>,
    pub meshes: Vec<Mesh>,
    // The mesh being read.
    material_id: Option<usize>,
    first_vertex: usize,
    indices: Vec<u32>,
    /// `f` lines so far, points and lines included (a mesh starts only after one).
    faces: usize,
    /// Whether the mesh's first corner had a normal, and whether a later one differed.
    normal_shape: Option<bool>,
    mixed: bool,
    /// Whether any corner of the mesh has a normal (the others get smooth ones).
    has_normals: bool,
    corners: Vec<Corner>,
    // Finding a corner's vertex, without a hash map (whose random accesses were most
    // of the time): the last vertex made from each position (stale when from an
    // earlier mesh, before `first_vertex`), and each vertex's texture coordinate and
    // normal with the vertex made before it from the same position.
    last_vertex_at: Vec<u32>,
    made_from: Vec<(u32, u32, u32)>,
    // A polygon's scratch space, kept between faces.
    polygon_vertices: Vec<u32>,
    polygon_positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
}

impl Geometry {
    /// One line without its end. `None`: the line is broken (a number that does not
    /// parse, a corner that names no data above it, …); the caller says what is wrong.
    pub fn line<'a>(&mut self, text: &'a str) -> Option<Line<'a>> {
        let mut words = text.split_whitespace();
        match words.next() {
            Some("v") => {
                let mut position = floats::<3>(&mut words)?;
                match (words.next(), words.next(), words.next(), words.next()) {
                    (None, ..) => {}
                    // A weight: the point is (x/w, y/w, z/w).
                    (Some(w), None, ..) => {
                        let w = parse_f32(w).filter(|w| *w != 0.0)?;
                        position = position.map(|p| p / w);
                    }
                    (Some(_), Some(_), Some(_), None) => {} // a colour: not used
                    _ => return None,
                }
                self.positions.push(Vec3::from(position));
                if !position.iter().all(|p| p.is_finite()) {
                    return Some(Line::NonFinite("v"));
                }
            }
            Some("vt") => {
                let tex_coord = floats::<2>(&mut words)?; // a third (w) is not used
                self.tex_coords.push(Vec2::from(tex_coord));
                if !tex_coord.iter().all(|t| t.is_finite()) {
                    return Some(Line::NonFinite("vt"));
                }
            }
            Some("vn") => {
                let normal = floats::<3>(&mut words)?;
                self.normals.push(Vec3::from(normal));
                if !normal.iter().all(|n| n.is_finite()) {
                    return Some(Line::NonFinite("vn"));
                }
            }
            Some("f") => {
                let mixed = self.face(words)?;
                return Some(if mixed {
                    Line::MixedNormals
                } else {
                    Line::Done
                });
            }
            Some("l") => return Some(Line::Polyline),
            Some("o") | Some("g") => return Some(Line::Group),
            // The rest of the line: a file name may hold spaces.
            Some("mtllib") => {
                let name = text.split_once(' ').unwrap_or_default().1.trim();
                return Some(Line::MaterialLibrary(name));
            }
            Some("usemtl") => {
                let name = text.split_once(' ').unwrap_or_default().1.trim();
                if name.is_empty() {
                    return None;
                }
                return Some(Line::UseMaterial(name));
            }
            // Comments, `s` and anything else the lab does not draw.
            _ => {}
        }
        Some(Line::Done)
    }

    /// `o` or `g`: the mesh so far ends, if it has faces.
    pub fn group(&mut self) {
        if self.faces > 0 {
            self.end_mesh();
        }
    }

    /// `usemtl`: a new mesh when the material changes after faces.
    pub fn use_material(&mut self, material: Option<usize>) {
        if material != self.material_id && self.faces > 0 {
            self.end_mesh();
        }
        self.material_id = material;
    }

    /// The end of the file: the last mesh, and what was read.
    pub fn finish(mut self) -> (Vec<Vertex>, Vec<Mesh>) {
        self.end_mesh();
        (self.vertices, self.meshes)
    }

    /// `None`: broken. `Some(true)`: the first face of the mesh to mix normals and none.
    fn face<'a>(&mut self, words: impl Iterator<Item = &'a str>) -> Option<bool> {
        self.corners.clear();
        let mixed_before = self.mixed;
        for word in words {
            let corner = self.corner(word)?;
            self.corners.push(corner);
        }
        if self.corners.is_empty() {
            return None;
        }
        self.faces += 1;
        let newly_mixed = self.mixed && !mixed_before;
        if self.corners.len() < 3 {
            return Some(newly_mixed); // a point or a line: not drawn
        }
        // The corners' vertices in order of first use, then the triangles over them.
        let corners = std::mem::take(&mut self.corners);
        let mut vertices = std::mem::take(&mut self.polygon_vertices);
        vertices.clear();
        vertices.extend(corners.iter().map(|&corner| self.vertex(corner)));
        if corners.len() == 3 {
            self.indices.extend_from_slice(&vertices);
        } else {
            let mut positions = std::mem::take(&mut self.polygon_positions);
            positions.clear();
            positions.extend(corners.iter().map(|c| self.positions[c.0 as usize]));
            let mut triangles = std::mem::take(&mut self.triangles);
            triangles.clear();
            triangulate(&positions, &mut triangles);
            let at = |k: u32| vertices[k as usize];
            (self.indices).extend(triangles.iter().flat_map(|t| t.map(at)));
            self.polygon_positions = positions;
            self.triangles = triangles;
        }
        self.corners = corners;
        self.polygon_vertices = vertices;
        Some(newly_mixed)
    }

    /// `v`, `v/vt`, `v//vn` or `v/vt/vn`, each index from 1 or negative from the end,
    /// naming data on the lines above.
    fn corner(&mut self, word: &str) -> Option<Corner> {
        let mut parts = word.as_bytes().split(|&b| b == b'/');
        let v = resolve(parts.next()?, self.positions.len())?;
        let vt = match parts.next() {
            None | Some([]) => MISSING,
            Some(part) => resolve(part, self.tex_coords.len())?,
        };
        let vn = match parts.next() {
            None | Some([]) => MISSING,
            Some(part) => resolve(part, self.normals.len())?,
        };
        if parts.next().is_some() {
            return None;
        }
        let has_normal = vn != MISSING;
        self.has_normals |= has_normal;
        self.mixed |= *self.normal_shape.get_or_insert(has_normal) != has_normal;
        Some((v, vt, vn))
    }

    /// The mesh's vertex for a corner: a new one the first time it is used (so vertices
    /// come in order of first use).
    fn vertex(&mut self, (v, vt, vn): Corner) -> u32 {
        let first = self.first_vertex as u32;
        if self.last_vertex_at.len() <= v as usize {
            self.last_vertex_at.resize(self.positions.len(), MISSING);
        }
        let last = self.last_vertex_at[v as usize];
        let mut candidate = last;
        while candidate != MISSING && candidate >= first {
            let (t, n, before) = self.made_from[candidate as usize];
            if (t, n) == (vt, vn) {
                return candidate - first;
            }
            candidate = before;
        }
        let new = self.vertices.len() as u32;
        self.last_vertex_at[v as usize] = new;
        self.made_from.push((vt, vn, last));
        self.vertices.push(Vertex {
            position: self.positions[v as usize],
            normal: self.normals.get(vn as usize).copied().unwrap_or(Vec3::ZERO),
            tex_coord: self
                .tex_coords
                .get(vt as usize)
                .copied()
                .unwrap_or(Vec2::ZERO),
        });
        new - first
    }

    fn end_mesh(&mut self) {
        self.meshes.push(Mesh {
            first_vertex: self.first_vertex,
            vertex_count: self.vertices.len() - self.first_vertex,
            indices: std::mem::take(&mut self.indices),
            material_id: self.material_id,
            has_normals: self.has_normals,
        });
        self.first_vertex = self.vertices.len();
        self.faces = 0;
        self.normal_shape = None;
        self.mixed = false;
        self.has_normals = false;
    }
}
