//! Files outside the fast reader's subset, read by tobj: from a capped, checked text,
//! with our material libraries, a panic caught, the line of an error found, and the
//! warnings tobj does not give.

use std::borrow::Cow;
use std::panic::AssertUnwindSafe;
use std::path::Path;

use anyhow::{bail, Result};
use glam::{Vec2, Vec3};

use super::{check, Materials, Mesh, Parsed, Vertex};
use crate::files;

pub(super) fn parse_with_tobj(path: &Path) -> Result<Parsed> {
    let (text, not_utf8) = files::read_text_lossy(path, files::Kind::Model)?;
    let text = super::logical_lines(&text);
    let (text, polylines) = without_polylines(&text);
    // Triangulated here, as the fast reader does: tobj fans every polygon.
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let libraries = std::cell::RefCell::new(Materials::default());
    let loaded = std::panic::catch_unwind(AssertUnwindSafe(|| {
        tobj::load_obj_buf(&mut text.as_bytes(), &options, |name| {
            let rest = name.to_string_lossy();
            match libraries.borrow_mut().load_line(path, &rest) {
                Some((materials, ids)) => Ok((materials, ids.into_iter().collect())),
                None => Err(tobj::LoadError::OpenFileFailed),
            }
        })
    }));
    let models = match loaded {
        Ok(Ok((models, _))) => models,
        Ok(Err(e)) => bail!("cannot read OBJ {}", check::locate_error(path, &text, &e)),
        Err(_) => bail!(
            "cannot read OBJ {}: the OBJ reader failed on this file",
            path.display()
        ),
    };
    let Materials {
        list,
        mut warnings,
        failed,
        names,
        ..
    } = libraries.into_inner();
    warnings.splice(0..0, not_utf8);
    warnings.extend(check::warnings(path, &text, (!failed).then_some(&names)));
    if let Some(first) = polylines.first() {
        let more = match polylines.len() {
            1 => String::new(),
            n => format!(" (and {} more)", n - 1),
        };
        warnings.push(format!(
            "warning: {}:{first}: `l` is a polyline{more}: lines are not drawn, only faces (`f`)",
            path.display()
        ));
    }
    let mut vertices = Vec::new();
    let mut meshes = Vec::new();
    for model in models {
        let mesh = model.mesh;
        let first_vertex = vertices.len();
        vertices.extend(mesh_vertices(&mesh));
        let indices = triangles(&mesh, &vertices[first_vertex..]);
        meshes.push(Mesh {
            first_vertex,
            vertex_count: vertices.len() - first_vertex,
            indices,
            material_id: mesh.material_id,
            has_normals: !mesh.normals.is_empty(),
        });
    }
    Ok(Parsed {
        vertices,
        meshes,
        materials: list,
        warnings,
    })
}

/// The text with each `l` line blanked (tobj reads a polyline of 3 or more points as a
/// face), and those lines' numbers.
fn without_polylines(text: &str) -> (Cow<'_, str>, Vec<usize>) {
    let is_polyline = |line: &str| line.split_whitespace().next() == Some("l");
    let numbers: Vec<usize> = (text.lines().enumerate())
        .filter(|(_, line)| is_polyline(line))
        .map(|(i, _)| i + 1)
        .collect();
    if numbers.is_empty() {
        return (Cow::Borrowed(text), numbers);
    }
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        if !is_polyline(line) {
            out.push_str(line);
        }
        out.push('\n');
    }
    (Cow::Owned(out), numbers)
}

/// A mesh's polygons (`face_arities`, empty when all are triangles) as triangles.
fn triangles(mesh: &tobj::Mesh, vertices: &[Vertex]) -> Vec<u32> {
    if mesh.face_arities.is_empty() {
        return mesh.indices.clone();
    }
    let mut indices = Vec::with_capacity(mesh.indices.len() * 3 / 2);
    let (mut positions, mut triangles, mut start) = (Vec::new(), Vec::new(), 0);
    for &arity in &mesh.face_arities {
        let polygon = &mesh.indices[start..start + arity as usize];
        start += arity as usize;
        positions.clear();
        positions.extend(polygon.iter().map(|&i| vertices[i as usize].position));
        triangles.clear();
        kernels::obj::triangulate(&positions, &mut triangles);
        indices.extend(
            triangles
                .iter()
                .flat_map(|t| t.map(|k| polygon[k as usize])),
        );
    }
    indices
}

fn mesh_vertices(mesh: &tobj::Mesh) -> Vec<Vertex> {
    let count = mesh.positions.len() / 3;
    (0..count)
        .map(|i| Vertex {
            position: Vec3::from_slice(&mesh.positions[3 * i..3 * i + 3]),
            normal: match mesh.normals.get(3 * i..3 * i + 3) {
                Some(n) => Vec3::from_slice(n),
                None => Vec3::ZERO,
            },
            tex_coord: match mesh.texcoords.get(2 * i..2 * i + 2) {
                Some(t) => Vec2::from_slice(t),
                None => Vec2::ZERO,
            },
        })
        .collect()
}
