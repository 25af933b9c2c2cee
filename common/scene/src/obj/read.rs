//! Reading an OBJ file: its lines to `kernels::obj::Geometry` (optimised even in debug
//! builds), the material libraries it names, the warnings for what it reads past, and
//! for a line it cannot read an error naming the file and line.
//!
//! The file is streamed line by line, in little memory. One with text the stream does
//! not take (bytes that are not UTF-8, old Mac line ends, backslash continuations, a
//! NUL) is read again whole as text (`files::read_text_lossy`, `logical_lines`), which
//! warns, joins or refuses, naming the line.

use std::collections::HashSet;
use std::io::{BufReader, Read};
use std::path::Path;

use anyhow::{bail, Result};
use kernels::obj::{Geometry, Line};

use super::{check, logical_lines, Materials, Parsed};
use crate::files::{self, Kind};

pub(super) fn parse(path: &Path) -> Result<Parsed> {
    let (file, _) = files::open(path, Kind::Model)?;
    let mut reader = BufReader::with_capacity(1 << 16, file.take(Kind::Model.cap()));
    let mut state = State::default();
    let streamed = kernels::obj::read_lines(&mut reader, &mut |number, text| {
        state.line(path, number, text)
    })?;
    if streamed.is_none() && state.broken.is_none() {
        let (text, not_utf8) = files::read_text_lossy(path, Kind::Model)?;
        state = State {
            not_utf8,
            ..State::default()
        };
        for (index, line) in logical_lines(&text).lines().enumerate() {
            if state.line(path, index + 1, line).is_none() {
                break;
            }
        }
    }
    if let Some(number) = state.broken {
        let (text, _) = files::read_text_lossy(path, Kind::Model)?;
        bail!(
            "cannot read OBJ {}",
            check::describe(path, &logical_lines(&text), number)
        );
    }
    Ok(state.finish(path))
}

/// The file's geometry and what it says of materials, with what to warn of.
#[derive(Default)]
struct State {
    geometry: Geometry,
    materials: Materials,
    not_utf8: Option<String>,
    warnings: Vec<String>,
    /// Unknown material names already warned about.
    warned: HashSet<String>,
    /// The first data line with a number that is not finite (and its key), and how many.
    non_finite: Option<(usize, &'static str)>,
    non_finite_lines: usize,
    /// The first `l` line, and how many.
    polyline: Option<usize>,
    polylines: usize,
    mixed_warned: bool,
    /// The line that could not be read.
    broken: Option<usize>,
}

impl State {
    /// `None`: the line is broken.
    fn line(&mut self, path: &Path, number: usize, text: &str) -> Option<()> {
        let Some(line) = self.geometry.line(text) else {
            self.broken = Some(number);
            return None;
        };
        match line {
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
                    let warning = check::unknown_material(path, number, name, &known);
                    self.warnings.push(warning);
                }
                self.geometry.use_material(material);
            }
            Line::NonFinite(key) => {
                self.non_finite.get_or_insert((number, key));
                self.non_finite_lines += 1;
            }
            Line::Polyline => {
                self.polyline.get_or_insert(number);
                self.polylines += 1;
            }
            Line::MixedNormals if !self.mixed_warned => {
                self.mixed_warned = true;
                self.warnings.push(format!(
                    "warning: {}:{number}: some corners of this mesh have normals and some not; \
                     give every corner of a mesh a normal (v//vn), or none",
                    path.display()
                ));
            }
            Line::MixedNormals => {}
        }
        Some(())
    }

    fn finish(self, path: &Path) -> Parsed {
        let (vertices, meshes) = self.geometry.finish();
        let Materials { list, warnings, .. } = self.materials;
        let mut all: Vec<String> = self.not_utf8.into_iter().collect();
        all.extend(warnings);
        all.extend(self.warnings);
        let more = |count: usize, what: &str| match count {
            0 | 1 => String::new(),
            n => format!(" (and {} more{what})", n - 1),
        };
        if let Some((first, key)) = self.non_finite {
            let what = match key {
                "v" => "faces using these positions are left out",
                "vn" => "smooth normals are used instead",
                _ => "0 is used instead",
            };
            all.push(format!(
                "warning: {}:{first}: `{key}` has a number that is not finite{}; {what}",
                path.display(),
                more(self.non_finite_lines, " lines")
            ));
        }
        if let Some(first) = self.polyline {
            all.push(format!(
                "warning: {}:{first}: `l` is a polyline{}: lines are not drawn, only faces (`f`)",
                path.display(),
                more(self.polylines, "")
            ));
        }
        Parsed {
            vertices,
            meshes,
            materials: list,
            warnings: all,
        }
    }
}
