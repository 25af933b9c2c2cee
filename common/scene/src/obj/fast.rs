//! A fast reader for the common subset of OBJ, giving exactly what tobj gives for it.
//!
//! tobj reads a line into a new `String`, keeps every face as a `Vec` of index triples
//! and only then builds the meshes, which is slow and holds several times the final
//! data in memory for a big file (docs/performance.md). This reads lines into one
//! buffer and builds the vertices and triangles as it goes. Anything outside the subset (`l` lines, `v` with
//! a `w` or colours, corners that mix texture coordinates and none in a mesh, indices
//! to data not yet defined, numbers that are not finite, non-ASCII text, anything tobj
//! would reject) makes it return `None`, and tobj reads the file instead, with its own
//! results and errors.
//!
//! Two things it reads better than tobj: corners that mix normals and none in one mesh
//! (tobj gives those another corner's normal; here they get smooth normals), and a
//! UTF-8 byte-order mark at the start (skipped).

use std::collections::HashSet;
use std::io::{BufReader, Read};
use std::path::Path;

use anyhow::Result;
use kernels::obj::{Geometry, Line};

use super::{check, Materials, Parsed};
use crate::files::{self, Kind};

/// `None`: the file is outside the subset (tobj reads it).
pub(super) fn parse(path: &Path) -> Result<Option<Parsed>> {
    let (file, _) = files::open(path, Kind::Model)?;
    let mut reader = BufReader::with_capacity(1 << 16, file.take(Kind::Model.cap()));
    let mut state = State::default();
    let read = kernels::obj::read_lines(&mut reader, &mut |number, text| {
        state.line_number = number;
        state.line(path, text)
    })?;
    if read.is_none() {
        return Ok(None);
    }
    let (vertices, meshes) = state.geometry.finish();
    let Materials { list, warnings, .. } = state.materials;
    Ok(Some(Parsed {
        vertices,
        meshes,
        materials: list,
        warnings: [warnings, state.warnings].concat(),
    }))
}

/// The file's geometry (in `kernels`, optimised even in debug builds) and what it says
/// of materials.
#[derive(Default)]
struct State {
    geometry: Geometry,
    materials: Materials,
    warnings: Vec<String>,
    /// Unknown material names already warned about.
    warned: HashSet<String>,
    line_number: usize,
}

impl State {
    /// `None`: outside the subset.
    fn line(&mut self, path: &Path, text: &[u8]) -> Option<()> {
        match self.geometry.line(text)? {
            Line::Done => {}
            Line::Group => self.geometry.group(),
            Line::MaterialLibrary(name) => {
                self.materials.load_line(path, name);
            }
            Line::UseMaterial(name) => {
                let material = self.materials.ids.get(name).copied();
                // Once per name: a file may switch to it thousands of times.
                if material.is_none() && !self.materials.failed && self.warned.insert(name.into()) {
                    let known: HashSet<&str> =
                        self.materials.ids.keys().map(String::as_str).collect();
                    let warning = check::unknown_material(path, self.line_number, name, &known);
                    self.warnings.push(warning);
                }
                self.geometry.use_material(material);
            }
        }
        Some(())
    }
}
