//! Files outside the fast reader's subset, read by tobj: from a capped, checked text,
//! with our material libraries, a panic caught, the line of an error found, and the
//! warnings tobj does not give.

use std::panic::AssertUnwindSafe;
use std::path::Path;

use anyhow::{bail, Result};
use glam::{Vec2, Vec3};

use super::{check, mtl, Materials, Mesh, Parsed, Vertex};
use crate::files;

pub(super) fn parse_with_tobj(path: &Path) -> Result<Parsed> {
    let text = files::read_text(path, files::Kind::Model)?;
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let libraries = std::cell::RefCell::new(Materials::default());
    let folder = path.parent().unwrap_or(Path::new(""));
    let loaded = std::panic::catch_unwind(AssertUnwindSafe(|| {
        tobj::load_obj_buf(&mut text.as_bytes(), &options, |name| {
            let library = folder.join(name);
            let mut libraries = libraries.borrow_mut();
            match mtl::load(&library) {
                Ok(loaded) => {
                    let ids = loaded.ids.iter().map(|(k, v)| (k.clone(), *v)).collect();
                    let result = Ok((loaded.materials.clone(), ids));
                    libraries.merge(path, Ok(loaded));
                    result
                }
                Err(e) => {
                    libraries.merge(path, Err(e));
                    Err(tobj::LoadError::OpenFileFailed)
                }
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
    warnings.extend(check::warnings(path, &text, (!failed).then_some(&names)));
    let mut vertices = Vec::new();
    let mut meshes = Vec::new();
    for model in models {
        let mesh = model.mesh;
        let first_vertex = vertices.len();
        vertices.extend(mesh_vertices(&mesh));
        meshes.push(Mesh {
            first_vertex,
            vertex_count: vertices.len() - first_vertex,
            indices: mesh.indices,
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
