//! A minimal indexed mesh with one face list per material, a grid helper, a winding
//! check and a Wavefront OBJ writer.

use std::fmt::Write as _;

use anyhow::{ensure, Result};
use glam::{Vec2, Vec3};

#[derive(Clone, Copy)]
pub struct Vertex {
    pub position: Vec3,
    pub uv: Vec2,
    pub normal: Vec3,
}

/// The faces drawn with one material. Each face lists 3 or 4 vertex indices,
/// counter-clockwise seen from the side its normals point to.
pub struct Group {
    pub material: String,
    pub faces: Vec<Vec<u32>>,
}

#[derive(Default)]
pub struct Mesh {
    pub vertices: Vec<Vertex>,
    pub groups: Vec<Group>,
}

impl Mesh {
    /// Starts a new group; later faces belong to it.
    pub fn begin_group(&mut self, material: &str) {
        self.groups.push(Group {
            material: material.to_owned(),
            faces: Vec::new(),
        });
    }

    pub fn add_vertex(&mut self, vertex: Vertex) -> u32 {
        self.vertices.push(vertex);
        (self.vertices.len() - 1) as u32
    }

    /// Adds a face, dropping corners that coincide with the previous one (a quad at a
    /// pole collapses into a triangle) and faces left with fewer than 3 corners.
    pub fn add_face(&mut self, corners: &[u32]) {
        let mut kept: Vec<u32> = Vec::with_capacity(corners.len());
        for &index in corners {
            let position = self.position(index);
            if kept
                .last()
                .is_none_or(|&last| self.position(last) != position)
            {
                kept.push(index);
            }
        }
        // The face closes on itself: the last corner may repeat the first.
        while kept.len() > 1 && self.position(kept[0]) == self.position(kept[kept.len() - 1]) {
            kept.pop();
        }
        if kept.len() >= 3 {
            let group = self.groups.last_mut().expect("begin_group before add_face");
            group.faces.push(kept);
        }
    }

    /// The position as written to the file, so coincidence is judged on what readers see.
    fn position(&self, index: u32) -> Vec3 {
        round5(self.vertices[index as usize].position)
    }

    /// Adds a (rows+1) × (columns+1) grid of vertices made by `vertex(row, column)` and
    /// a quad per cell. Quads go (r,c) → (r+1,c) → (r+1,c+1) → (r,c+1), reversed when
    /// `reverse` is set; `check_winding` tells whether the choice was right.
    pub fn add_grid(
        &mut self,
        rows: u32,
        columns: u32,
        reverse: bool,
        mut vertex: impl FnMut(u32, u32) -> Vertex,
    ) {
        let first = self.vertices.len() as u32;
        for row in 0..=rows {
            for column in 0..=columns {
                self.add_vertex(vertex(row, column));
            }
        }
        let index = |row: u32, column: u32| first + row * (columns + 1) + column;
        for row in 0..rows {
            for column in 0..columns {
                let mut quad = [
                    index(row, column),
                    index(row + 1, column),
                    index(row + 1, column + 1),
                    index(row, column + 1),
                ];
                if reverse {
                    quad.reverse();
                }
                self.add_face(&quad);
            }
        }
    }

    /// Number of triangles a renderer gets after fanning each face.
    pub fn triangle_count(group: &Group) -> usize {
        group.faces.iter().map(|face| face.len() - 2).sum()
    }

    pub fn bounds(&self) -> (Vec3, Vec3) {
        let positions = self.vertices.iter().map(|vertex| vertex.position);
        let min = positions.clone().fold(Vec3::INFINITY, Vec3::min);
        let max = positions.fold(Vec3::NEG_INFINITY, Vec3::max);
        (min, max)
    }

    /// Back-face culling is on in the viewer, so every fanned triangle must wind
    /// counter-clockwise around the side its vertex normals point to. Checked on the
    /// positions as written (5 decimals), always, not only in debug builds.
    pub fn check_winding(&self) -> Result<()> {
        for vertex in &self.vertices {
            let length = vertex.normal.length();
            ensure!((length - 1.0).abs() < 1e-4, "normal of length {length}");
        }
        for group in &self.groups {
            for face in &group.faces {
                let corner = |i: usize| self.position(face[i]);
                for i in 1..face.len() - 1 {
                    let (a, b, c) = (corner(0), corner(i), corner(i + 1));
                    let geometric = (b - a).cross(c - a);
                    let average: Vec3 = [face[0], face[i], face[i + 1]]
                        .iter()
                        .map(|&index| self.vertices[index as usize].normal)
                        .sum();
                    ensure!(
                        geometric.dot(average) > 0.0,
                        "{}: triangle {a} {b} {c} winds against its normals",
                        group.material
                    );
                }
            }
        }
        Ok(())
    }

    /// Writes the mesh as OBJ text. Every vertex gets one `v`, `vt` and `vn` line, so a
    /// face corner uses the same index for all three.
    pub fn to_obj(&self, header: &str, mtllib: &str) -> String {
        let mut out = String::new();
        for line in header.lines() {
            writeln!(out, "# {line}").unwrap();
        }
        writeln!(out, "mtllib {mtllib}").unwrap();
        for vertex in &self.vertices {
            let p = vertex.position;
            writeln!(out, "v {} {} {}", num(p.x), num(p.y), num(p.z)).unwrap();
        }
        for vertex in &self.vertices {
            writeln!(out, "vt {} {}", num(vertex.uv.x), num(vertex.uv.y)).unwrap();
        }
        for vertex in &self.vertices {
            let n = vertex.normal;
            writeln!(out, "vn {} {} {}", num(n.x), num(n.y), num(n.z)).unwrap();
        }
        for group in &self.groups {
            writeln!(out, "o {0}\nusemtl {0}", group.material).unwrap();
            for face in &group.faces {
                out.push('f');
                for &index in face {
                    let one_based = index + 1;
                    write!(out, " {one_based}/{one_based}/{one_based}").unwrap();
                }
                out.push('\n');
            }
        }
        out
    }
}

fn round5(v: Vec3) -> Vec3 {
    (v * 1e5).round() / 1e5
}

/// Five decimals, without the "-0.00000" that tiny negative values would print.
fn num(value: f32) -> String {
    let text = format!("{value:.5}");
    if text == "-0.00000" {
        "0.00000".to_owned()
    } else {
        text
    }
}
