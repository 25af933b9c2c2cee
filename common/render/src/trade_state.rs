//! What the picks change in a running lab: its own program built from the student's
//! shader with the variant's text (the lab's program stays, and so do the files), and
//! the GL state of the frame (the sRGB encode).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glow::HasContext;

use crate::shader::vertex_shader_path;
use crate::shader::{build_program, read_source, Program};
use lab_scene::settings::CLEAR_COLOUR;
use lab_scene::trade::{shader, Selection, Trade, COMMAND_LINE};

/// The picks of a lab, and the program their shader variant was built into.
#[derive(Default)]
pub struct Active {
    pub selection: Selection,
    /// The variant's program and the lab's program (its GL name) and file it came from.
    variant: Option<(Program, glow::Program, PathBuf)>,
    /// Why the variant could not be built, shown until the picks or the shader change.
    pub error: Option<String>,
    /// The lab's program and file the last attempt was for, good or bad.
    tried: Option<(glow::Program, PathBuf, Selection)>,
    swapped: bool,
    /// Set while a frame is drawn with the lab's own variants (the panel's comparison):
    /// the variant's program stays built and unused, so nothing is recompiled.
    pub suspended: bool,
}

impl Active {
    pub fn new(selection: Selection) -> Active {
        Active {
            selection,
            ..Active::default()
        }
    }

    /// Changes the picks; the variant's program is rebuilt at the next frame if the
    /// shader's text changes with them.
    pub fn set(&mut self, selection: Selection) {
        self.selection = selection;
    }

    /// Before a frame: puts the variant's program in `program`'s place (rebuilding it
    /// when the lab's program, its file or the picks changed). A variant that cannot
    /// be built leaves the lab's program drawing, with [`Active::error`] saying why.
    pub fn swap_in(&mut self, gl: &Arc<glow::Context>, program: &mut Program, fragment: &Path) {
        if self.suspended {
            return;
        }
        let key = (
            *program.program,
            fragment.to_path_buf(),
            self.selection.clone(),
        );
        if self.tried.as_ref() != Some(&key) {
            self.rebuild(gl, *program.program, fragment);
            self.tried = Some(key);
        }
        if let Some((variant, _, _)) = &mut self.variant {
            std::mem::swap(program, variant);
            self.swapped = true;
        }
    }

    /// After a frame: the lab's program back in its place.
    pub fn swap_out(&mut self, program: &mut Program) {
        if std::mem::take(&mut self.swapped) {
            if let Some((variant, _, _)) = &mut self.variant {
                std::mem::swap(program, variant);
            }
        }
    }

    fn rebuild(&mut self, gl: &Arc<glow::Context>, base: glow::Program, fragment: &Path) {
        self.variant = None;
        self.error = None;
        let built = (|| -> Result<Option<Program>, String> {
            let source = read_source(fragment).map_err(|e| format!("{e:#}"))?;
            let Some(text) = shader::transform(&self.selection, &source)? else {
                return Ok(None);
            };
            let vertex = read_source(&vertex_shader_path()).map_err(|e| format!("{e:#}"))?;
            build_program(gl, (&vertex_shader_path(), &vertex), (fragment, &text))
                .map(Some)
                .map_err(|e| format!("{e:#}"))
        })();
        match built {
            Ok(Some(program)) => self.variant = Some((program, base, fragment.to_path_buf())),
            Ok(None) => {}
            Err(e) => {
                let error = format!(
                    "error: the trade {} cannot be drawn with {}: {e}\n(drawing the lab's \
                     variants)",
                    self.selection,
                    fragment.display()
                );
                // Said once, where the window's other messages go.
                eprintln!("{error}");
                self.error = Some(error);
            }
        }
    }

    /// After the lab's clear, inside its scissor: the encode of the picked variant. The
    /// clear colour is stored as that variant stores any colour, as a program that
    /// encodes in its shader must encode its clear colour too.
    pub fn after_clear(&self, gl: &glow::Context) {
        if self.suspended {
            return;
        }
        let encode: fn(f32) -> f32 = match self.selection.get(Trade::Encoding) {
            "pow" => |c| c.max(0.0).powf(1.0 / 2.2),
            "none" => |c| c,
            _ => return,
        };
        let [r, g, b] = CLEAR_COLOUR.to_array().map(encode);
        // SAFETY: state calls on the context current on this thread; they take no names.
        unsafe {
            gl.disable(glow::FRAMEBUFFER_SRGB);
            gl.clear_color(r, g, b, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT);
        }
    }

    /// The picks `--trade` asked for (the lab's when none), for a lab being made.
    pub fn from_command_line() -> Active {
        Active::new(COMMAND_LINE.get().cloned().unwrap_or_default())
    }
}
