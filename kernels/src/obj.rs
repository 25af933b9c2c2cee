//! The geometry of the common subset of OBJ, line by line, giving exactly what tobj
//! gives for it: `v`, `vt`, `vn`, and `f` cut into triangles ([`triangulate`]: the fan
//! tobj makes, for a convex polygon), each mesh's vertices the
//! distinct corners in order of first use. The caller reads the file, handles the other
//! lines (materials, groups) and says where a mesh ends; `lab_scene::obj` does that.

use glam::{Vec2, Vec3};

mod triangulate;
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

/// A line that is not geometry, for the caller.
#[derive(Debug, PartialEq)]
pub enum Line<'a> {
    /// Read here (geometry), or one tobj ignores (comments, `s`, …).
    Done,
    /// `o` or `g`: a new mesh from the next face on.
    Group,
    /// `mtllib`, with the rest of the line as tobj reads it.
    MaterialLibrary(&'a str),
    /// `usemtl`, with a non-empty name.
    UseMaterial(&'a str),
}

/// Calls `each` with every line of `reader` and its number (from 1), without its "\n"
/// or "\r\n" (as `BufRead::lines`) and, on the first line, without a UTF-8 byte-order
/// mark. `Ok(None)` as soon as a line is not ASCII, holds a CR or a NUL, ends in a
/// backslash, or `each` returns `None`.
pub fn read_lines(
    reader: &mut dyn std::io::BufRead,
    each: &mut dyn FnMut(usize, &[u8]) -> Option<()>,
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
        // A CR inside (an old Mac file's line ends), a backslash continuation or a NUL
        // (a binary file): for the caller's other reader, which joins or refuses.
        let continued = text.trim_ascii_end().ends_with(b"\\");
        let odd = text.iter().any(|&b| b == b'\r' || b == 0);
        if !text.is_ascii() || odd || continued || each(number, text).is_none() {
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
    /// `f` lines so far, points and lines included (tobj starts a mesh only after one).
    faces: usize,
    /// Whether the corners have a texture coordinate: all or none in a mesh.
    shape: Option<bool>,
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
    /// One ASCII line without its end. `None`: outside the subset (tobj reads the file).
    pub fn line<'a>(&mut self, text: &'a [u8]) -> Option<Line<'a>> {
        // ASCII, checked: the same words as tobj's `split_whitespace`.
        if text.contains(&0x0b) {
            return None; // vertical tab: whitespace to tobj, not to split_ascii_whitespace
        }
        let text = std::str::from_utf8(text).ok()?;
        let mut words = text.split_ascii_whitespace();
        match words.next() {
            Some("v") => {
                let position = floats::<3>(&mut words)?;
                if words.next().is_some() || !position.iter().all(|p| p.is_finite()) {
                    return None; // a w or colours, or a number to warn about: tobj's path
                }
                self.positions.push(Vec3::from(position));
            }
            Some("vt") => {
                let tex_coord = floats::<2>(&mut words)?; // tobj ignores a third
                if !tex_coord.iter().all(|t| t.is_finite()) {
                    return None; // tobj reads it, and the warning names the line
                }
                self.tex_coords.push(Vec2::from(tex_coord));
            }
            Some("vn") => {
                let normal = floats::<3>(&mut words)?;
                if !normal.iter().all(|n| n.is_finite()) {
                    return None;
                }
                self.normals.push(Vec3::from(normal));
            }
            Some("f") => self.face(words)?,
            Some("l") => return None,
            Some("o") | Some("g") => return Some(Line::Group),
            // tobj's own reading of the name.
            Some("mtllib") => {
                let name = text.split_once(' ').unwrap_or_default().1.trim();
                return Some(Line::MaterialLibrary(name));
            }
            Some("usemtl") => {
                let name = text.split_once(' ').unwrap_or_default().1.trim();
                if name.is_empty() {
                    return None; // tobj's error
                }
                return Some(Line::UseMaterial(name));
            }
            // Comments, `s` and anything else tobj ignores.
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

    fn face<'a>(&mut self, words: impl Iterator<Item = &'a str>) -> Option<()> {
        self.corners.clear();
        for word in words {
            let corner = self.corner(word)?;
            self.corners.push(corner);
        }
        if self.corners.is_empty() {
            return None; // tobj's error
        }
        self.faces += 1;
        if self.corners.len() < 3 {
            return Some(()); // a point or a line: ignored, as the loader asks tobj to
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
        Some(())
    }

    /// `v`, `v/vt`, `v//vn` or `v/vt/vn`, each index from 1 or negative from the end.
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
        let shape = vt != MISSING;
        self.has_normals |= vn != MISSING;
        // tobj lines up a mesh's texture coordinates only when every corner has one or
        // none does.
        (*self.shape.get_or_insert(shape) == shape).then_some((v, vt, vn))
    }

    /// The mesh's vertex for a corner: a new one the first time it is used (so vertices
    /// come in order of first use, as tobj makes them).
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
        self.shape = None;
        self.has_normals = false;
    }
}

/// The first `N` words as numbers, parsed as tobj parses them.
fn floats<'a, const N: usize>(words: &mut impl Iterator<Item = &'a str>) -> Option<[f32; N]> {
    let mut values = [0.0; N];
    for value in &mut values {
        *value = parse_f32(words.next()?)?;
    }
    Some(values)
}

/// `text` as an `f32`, exactly as `str::parse` gives it (tobj's parse), in a fifth of the
/// time for what exporters write. A plain decimal of at most 9 digits whose digits make
/// an integer up to 2^24 takes Clinger's fast path: that integer and the power of ten
/// are both exact in `f32`, so the one division rounds correctly. Anything else is
/// handed to `str::parse`.
fn parse_f32(text: &str) -> Option<f32> {
    const POWERS_OF_TEN: [f32; 10] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9];
    let bytes = text.as_bytes();
    let (negative, digits) = match bytes.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, bytes),
    };
    let (mut integer, mut count, mut decimals, mut point) = (0u32, 0, 0, false);
    for &byte in digits {
        match byte {
            b'0'..=b'9' if count < 9 => {
                integer = integer * 10 + (byte - b'0') as u32;
                count += 1;
                decimals += point as usize;
            }
            b'.' if !point => point = true,
            _ => return text.parse().ok(),
        }
    }
    if count == 0 || integer > 1 << 24 {
        return text.parse().ok();
    }
    let value = integer as f32 / POWERS_OF_TEN[decimals];
    Some(if negative { -value } else { value })
}

/// An OBJ index (from 1, or negative counting back from the end) as an index into the
/// `count` items read so far; `None` for 0 or an item not (yet) defined. Digits with an
/// optional sign, as `isize::from_str` (tobj's parse) takes them.
fn resolve(text: &[u8], count: usize) -> Option<u32> {
    let (negative, digits) = match text.split_first()? {
        (b'-', rest) => (true, rest),
        (b'+', rest) => (false, rest),
        _ => (false, text),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut number = 0i64;
    for &digit in digits {
        if !digit.is_ascii_digit() {
            return None;
        }
        number = number * 10 + (digit - b'0') as i64;
    }
    let index = if negative {
        count as i64 - number
    } else {
        number - 1
    };
    (0..count as i64).contains(&index).then_some(index as u32)
}

#[cfg(test)]
mod tests {
    use super::parse_f32;

    #[test]
    fn numbers_parse_exactly_as_str_parse_does() {
        let mut cases: Vec<String> = [
            "0",
            "-0",
            "1",
            "-1.5",
            "0.616580",
            "-0.754090",
            "1.",
            ".5",
            "-.5",
            ".",
            "-",
            "",
            "+1.5",
            "1e5",
            "1.5e-3",
            "inf",
            "NaN",
            "16777216",
            "16777217",
            "0.16777217",
            "123456789",
            "1234567890",
            "0.000000001",
            "1.2.3",
            "--1",
            "1-",
            "99999999.9",
        ]
        .map(String::from)
        .to_vec();
        // Pseudo-random decimals of 1 to 9 digits with the point anywhere.
        let mut seed = 12345u64;
        for _ in 0..200_000 {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let digits = 1 + (seed >> 60) as usize % 9;
            let mut text = format!("{:09}", (seed >> 20) % 1_000_000_000)[9 - digits..].to_string();
            let point = (seed >> 8) as usize % (digits + 1);
            text.insert(point, '.');
            if seed & 1 == 1 {
                text.insert(0, '-');
            }
            cases.push(text);
        }
        for text in &cases {
            let expected = text.parse::<f32>().ok();
            let got = parse_f32(text);
            assert_eq!(
                got.map(f32::to_bits),
                expected.map(f32::to_bits),
                "`{text}`"
            );
        }
    }
}
