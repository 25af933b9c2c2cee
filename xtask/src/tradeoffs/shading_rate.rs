//! Row 5, shading rate: the lighting of the specular steps (5 to 9) per pixel (the
//! lab) or per vertex (Gouraud), against the f64 reference.
//!
//! Gouraud needs its own vertex shader, so its program is built here with common's
//! `build_program` from `xtask/shaders/tradeoffs/gouraud_*.glsl` and put in the Lab in
//! place of the step's; the Lab still sets every uniform and draws.

use std::sync::Arc;

use anyhow::Result;
use common::glow;
use lab_render::shader::{build_program, read_source};
use lab_render::Lab;

use super::frames::{self, variant_shader};
use super::images::ImageError;
use super::references::References;
use super::report::{self, Section, SummaryRow, Table, ERROR_COLUMNS};
use super::targets::ColourFormat;
use super::timing::{self, Timing};

/// `source` with `#define STEP n` after its `#version` line.
fn with_step(source: &str, step: usize) -> String {
    let (version, rest) = source.split_once('\n').unwrap_or((source, ""));
    format!("{version}\n#define STEP {step}\n{rest}")
}

/// The lab of `step` drawing with the Gouraud program.
pub fn gouraud_lab(gl: &Arc<glow::Context>, step: usize) -> Result<Lab> {
    let mut lab = frames::lab(gl, all_steps::step(step), None)?;
    let (vertex, fragment) = (
        variant_shader("gouraud_vertex.glsl"),
        variant_shader("gouraud_fragment.glsl"),
    );
    let vertex_source = with_step(&read_source(&vertex)?, step);
    let fragment_source = with_step(&read_source(&fragment)?, step);
    let program = build_program(gl, (&vertex, &vertex_source), (&fragment, &fragment_source))?;
    lab.program = program;
    Ok(lab)
}

/// One step's frame shaded per pixel and per vertex, against the reference.
struct StepRates {
    step: usize,
    per_pixel: ImageError,
    per_vertex: ImageError,
    /// Per pixel, per vertex.
    timings: Vec<Timing>,
}

/// What was measured: steps 5 to 9.
pub struct ShadingRate {
    steps: Vec<StepRates>,
    ball_triangles: usize,
}

pub fn measure(
    gl: &Arc<glow::Context>,
    references: &References,
    frames_to_time: usize,
) -> Result<ShadingRate> {
    let mut steps = Vec::new();
    for n in 5..=9 {
        let mut per_pixel = frames::lab(gl, all_steps::step(n), None)?;
        let mut gouraud = gouraud_lab(gl, n)?;
        let reference = references.step(n);
        let interior = Some(&references.interior[..]);
        let pixel_error = ImageError::between(
            &frames::render_exact(gl, &mut per_pixel)?,
            reference,
            interior,
        );
        let vertex_error = ImageError::between(
            &frames::render_exact(gl, &mut gouraud)?,
            reference,
            interior,
        );
        let timings = {
            let (a, _ta) = frames::contender(gl, &mut per_pixel, ColourFormat::Srgb8)?;
            let (b, _tb) = frames::contender(gl, &mut gouraud, ColourFormat::Srgb8)?;
            timing::time_in_turn(gl, &mut [a, b], frames_to_time)
        };
        steps.push(StepRates {
            step: n,
            per_pixel: pixel_error,
            per_vertex: vertex_error,
            timings,
        });
    }
    Ok(ShadingRate {
        steps,
        ball_triangles: ball_triangles(),
    })
}

impl ShadingRate {
    /// The section, and the summary's rows.
    pub fn report(&self, summary: &mut Vec<SummaryRow>) -> Section {
        let mut section = Section::new(
            "5. Shading rate: per pixel or per vertex (Gouraud)",
            "The lab shades every pixel: the vertex shader only hands on the position and the \
             normal. Gouraud shading computes the same lighting once per vertex and interpolates \
             the light over the triangle (`xtask/shaders/tradeoffs/gouraud_vertex.glsl` and \
             `gouraud_fragment.glsl`, the diffuse texture still applied per pixel, the \
             environment looked up per vertex at its top level). Both against the f64 \
             reference on the interior pixels, steps 5 to 9, on the default shader ball.",
        );
        let mut table = Table::new(
            &[
                &["step", "shading"][..],
                &ERROR_COLUMNS[..],
                &["ms / frame", "against per pixel"],
            ]
            .concat(),
        );
        for rates in &self.steps {
            let (n, timings) = (rates.step, &rates.timings);
            for (name, error, time) in [
                ("per pixel (the lab)", rates.per_pixel, timings[0]),
                ("per vertex (Gouraud)", rates.per_vertex, timings[1]),
            ] {
                let mut cells = vec![all_steps::step(n).name.to_string(), name.into()];
                cells.extend(report::error_cells(&error));
                cells.push(time.text());
                cells.push(if name.starts_with("per vertex") {
                    report::cost_change(&time, &timings[0])
                } else {
                    String::new()
                });
                table.row(cells);
                if n == 9 || n == 6 {
                    summary.push(SummaryRow {
                        trade: format!("5. shading rate, step {n}"),
                        variant: name.into(),
                        error: Some(error),
                        quantity: String::new(),
                        cost: Some(time),
                    });
                }
            }
        }
        section.table(&table);
        let step9 = self.steps.iter().find(|r| r.step == 9);
        let StepRates {
            per_pixel: pixel,
            per_vertex: vertex,
            timings,
            ..
        } = step9.expect("step 9 measured");
        section.takeaway = format!(
            "On step 9, Gouraud shading is off by up to {} codes (mean {}, {} of the pixels \
             more than one code) where per-pixel shading is off by {} at most; per-vertex \
             lighting changes the frame time by {} on this {}-triangle ball.",
            report::codes(vertex.max),
            report::codes(vertex.mean),
            report::percent(vertex.over_one_code),
            report::codes(pixel.max),
            report::cost_change(&timings[1], &timings[0]),
            self.ball_triangles,
        );
        section
    }
}

fn ball_triangles() -> usize {
    let mesh = xtask::ball::shader_ball(xtask::ball::DEFAULT_TESSELLATION);
    mesh.groups
        .iter()
        .map(xtask::ball::mesh::Mesh::triangle_count)
        .sum()
}
