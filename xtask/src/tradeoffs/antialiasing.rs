//! Row 6, anti-aliasing: one sample per pixel (the lab) and MSAA 2×, 4×, 8× (where GL
//! offers them) against a 16× supersampled reference: the frame rendered at 4× the
//! width and height and box-filtered in linear light.

use std::cell::RefCell;
use std::sync::Arc;

use anyhow::Result;
use common::glow;
use lab_render::Lab;

use super::frames::{self, HEIGHT, WIDTH};
use super::images::{box_downsample, CodeImage, ImageError};
use super::references::References;
use super::report::{self, Section, SummaryRow, Table, ERROR_COLUMNS};
use super::targets::{self, ColourFormat, Target};
use super::timing::{self, Contender, Timing};

const STEP: usize = 9;
const SUPERSAMPLING: u32 = 4; // per axis: 16 samples per pixel
const MSAA_SAMPLES: [i32; 3] = [2, 4, 8];

/// The errors of one way of sampling (over all pixels, the edges, the interior), or why
/// it could not be measured. Rows are (name, the samples GL gave, this).
type Measured = Result<[ImageError; 3], String>;

/// One multisampled frame, resolved by GL, as exact codes.
fn render_msaa(gl: &Arc<glow::Context>, lab: &mut Lab, samples: i32) -> Result<(CodeImage, i32)> {
    let msaa = Target::new(gl, WIDTH, HEIGHT, ColourFormat::Float32, samples)?;
    let resolved = Target::new(gl, WIDTH, HEIGHT, ColourFormat::Float32, 0)?;
    frames::draw(gl, lab, &msaa);
    msaa.resolve_into(gl, &resolved);
    let image = CodeImage::from_linear_f32(WIDTH, HEIGHT, &resolved.read_linear(gl));
    let allocated = msaa.samples;
    Ok((image, allocated))
}

fn render_supersampled(gl: &Arc<glow::Context>, lab: &mut Lab) -> Result<CodeImage> {
    let (w, h) = (WIDTH * SUPERSAMPLING, HEIGHT * SUPERSAMPLING);
    let target = Target::new(gl, w, h, ColourFormat::Float32, 0)?;
    frames::draw(gl, lab, &target);
    let linear = box_downsample(w, &target.read_linear(gl), SUPERSAMPLING);
    Ok(CodeImage::from_linear(WIDTH, HEIGHT, &linear))
}

/// What was measured: GL's limits, each way of sampling's errors, and the times (one per
/// row that could be measured, then the supersampled render's).
pub struct Antialiasing {
    max_samples: i32,
    max_size: i32,
    edge_pixels: usize,
    interior_pixels: usize,
    rows: Vec<ErrorRow>,
    timings: Vec<Timing>,
}

/// A row of the table: the variant, the samples GL gave, and its errors (all pixels,
/// at edges, inside) or why it has none.
type ErrorRow = (String, Option<i32>, Measured);

pub fn measure(
    gl: &Arc<glow::Context>,
    references: &References,
    frames_to_time: usize,
) -> Result<Antialiasing> {
    let (max_samples, max_size) = targets::limits(gl);
    if (WIDTH * SUPERSAMPLING).max(HEIGHT * SUPERSAMPLING) as i32 > max_size {
        anyhow::bail!("the supersampled reference needs renderbuffers larger than {max_size}");
    }
    let mut lab = frames::lab(gl, all_steps::step(STEP), None)?;
    let edges = references.edges();
    let interior = &references.interior;
    let rows = error_rows(gl, &mut lab, max_samples, [&edges, interior])?;
    let timings = time_rows(gl, lab, &rows, frames_to_time)?;
    Ok(Antialiasing {
        max_samples,
        max_size,
        edge_pixels: edges.iter().filter(|&&e| e).count(),
        interior_pixels: interior.iter().filter(|&&i| i).count(),
        rows,
        timings,
    })
}

/// One sample and each MSAA count against the supersampled reference, over all pixels
/// and the `[edges, interior]` masks.
fn error_rows(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    max_samples: i32,
    [edges, interior]: [&[bool]; 2],
) -> Result<Vec<ErrorRow>> {
    let reference = render_supersampled(gl, lab)?;
    let mut rows: Vec<ErrorRow> = Vec::new();
    let measure_image = |image: &CodeImage| {
        [
            ImageError::between(image, &reference, None),
            ImageError::between(image, &reference, Some(edges)),
            ImageError::between(image, &reference, Some(interior)),
        ]
    };
    let single = frames::render_exact(gl, lab)?;
    rows.push((
        "1 sample (the lab)".into(),
        Some(0),
        Ok(measure_image(&single)),
    ));
    for samples in MSAA_SAMPLES {
        let name = format!("MSAA {samples}×");
        if samples > max_samples {
            rows.push((
                name,
                None,
                Err(format!("not offered (GL_MAX_SAMPLES is {max_samples})")),
            ));
            continue;
        }
        match render_msaa(gl, lab, samples) {
            Ok((image, allocated)) => rows.push((name, Some(allocated), Ok(measure_image(&image)))),
            Err(e) => rows.push((name, None, Err(format!("failed: {e:#}")))),
        }
    }
    Ok(rows)
}

/// The cost of one sample, of each MSAA count that rendered, and of the supersampled
/// frame, timed in turns, in the lab's SRGB8 format; MSAA frames include the resolve.
fn time_rows(
    gl: &Arc<glow::Context>,
    lab: Lab,
    rows: &[ErrorRow],
    frames_to_time: usize,
) -> Result<Vec<Timing>> {
    let lab = RefCell::new(lab);
    let single_target = Target::new(gl, WIDTH, HEIGHT, ColourFormat::Srgb8, 0)?;
    let mut msaa_targets = Vec::new();
    for (_, allocated, result) in &rows[1..] {
        if result.is_ok() {
            let samples = allocated.unwrap_or(0);
            msaa_targets.push(Target::new(
                gl,
                WIDTH,
                HEIGHT,
                ColourFormat::Srgb8,
                samples,
            )?);
        }
    }
    let big = Target::new(
        gl,
        WIDTH * SUPERSAMPLING,
        HEIGHT * SUPERSAMPLING,
        ColourFormat::Srgb8,
        0,
    )?;
    let timings = {
        let mut contenders: Vec<Contender> = Vec::new();
        contenders.push(Box::new(|gl| {
            frames::draw(gl, &mut lab.borrow_mut(), &single_target)
        }));
        for msaa in &msaa_targets {
            let (lab, single_target) = (&lab, &single_target);
            contenders.push(Box::new(move |gl| {
                frames::draw(gl, &mut lab.borrow_mut(), msaa);
                msaa.resolve_into(gl, single_target);
            }));
        }
        contenders.push(Box::new(|gl| frames::draw(gl, &mut lab.borrow_mut(), &big)));
        timing::time_in_turn(gl, &mut contenders, frames_to_time)
    };
    Ok(timings)
}

impl Antialiasing {
    /// The section, and the summary's rows.
    pub fn report(&self, summary: &mut Vec<SummaryRow>) -> Section {
        let (big_width, big_height) = (WIDTH * SUPERSAMPLING, HEIGHT * SUPERSAMPLING);
        let mut section = self.introduction();
        let (mut table, measured) = self.measured_rows(summary);
        let supersampled = self.supersampled_row(&mut table, summary, measured.len());
        section.table(&table);
        section.paragraph(format!(
            "The supersampled time is the {big_width}×{big_height} render alone; the box filter \
         ran on the CPU and is not counted."
        ));
        section.takeaway = takeaway(&measured, &supersampled);
        section
    }

    /// The section's title and what it measures, with GL's limits.
    fn introduction(&self) -> Section {
        let Antialiasing {
            max_samples,
            max_size,
            edge_pixels,
            interior_pixels,
            ..
        } = self;
        let (big_width, big_height) = (WIDTH * SUPERSAMPLING, HEIGHT * SUPERSAMPLING);
        let samples_per_pixel = SUPERSAMPLING * SUPERSAMPLING;
        let mut section = Section::new(
            "6. Anti-aliasing",
            &format!(
                "The lab samples each pixel once, at its centre, so edges are stair-stepped. MSAA \
             takes several coverage samples per pixel and shades once per pixel per triangle; \
             GL averages them when the multisampled buffer is resolved (a blit). The reference \
             is step {STEP} rendered at {big_width}×{big_height} ({samples_per_pixel} samples per \
             pixel, each shaded) and averaged over {SUPERSAMPLING}×{SUPERSAMPLING} blocks in \
             linear light. Errors over all pixels, over the edge pixels (near a silhouette, \
             crease or depth step: the pixels the reference comparison's interior mask leaves out) and over \
             the interior ones. MSAA frames are rendered to RGBA32F and resolved there for the \
             errors, and to SRGB8 (with the resolve) for the times. A software renderer such as \
             llvmpipe rasterizes, depth-tests, stores and resolves every sample on the CPU; a \
             GPU does that in fixed-function hardware, so MSAA's cost here is not a GPU's."
            ),
        );
        section.paragraph(format!(
            "This GL allows up to {max_samples} samples (`GL_MAX_SAMPLES`) and renderbuffers up \
         to {max_size} pixels a side. {edge_pixels} edge pixels, {interior_pixels} interior.",
        ));
        section
    }

    /// The table with a row per way of sampling, and what each measured one gave: its
    /// name, its errors at edges and its time.
    fn measured_rows(&self, summary: &mut Vec<SummaryRow>) -> (Table, Vec<Measurement>) {
        let Antialiasing { rows, timings, .. } = self;
        let mut table = Table::new(
            &[
                &["samples", "GL gave"][..],
                &ERROR_COLUMNS[..],
                &["mean at edges", "p99 at edges", "mean inside", "ms / frame"],
            ]
            .concat(),
        );
        let mut timing_index = 0;
        let mut measured = Vec::new();
        for (name, allocated, result) in rows {
            let mut cells = vec![
                name.clone(),
                allocated.map_or("–".into(), |s| s.max(1).to_string()),
            ];
            match result {
                Ok([all, at_edges, inside]) => {
                    let time = timings[timing_index];
                    timing_index += 1;
                    cells.extend(report::error_cells(all));
                    cells.extend([
                        report::codes(at_edges.mean),
                        report::codes(at_edges.p99),
                        report::codes(inside.mean),
                        time.text(),
                    ]);
                    summary.push(SummaryRow {
                        trade: "6. anti-aliasing, step 9".into(),
                        variant: name.clone(),
                        error: Some(*all),
                        quantity: format!("edges mean {}", report::codes(at_edges.mean)),
                        cost: Some(time),
                    });
                    measured.push((name.clone(), *at_edges, time));
                }
                Err(why) => {
                    cells.push(why.clone());
                    cells.extend(std::iter::repeat_n(String::new(), ERROR_COLUMNS.len() + 3));
                }
            }
            table.row(cells);
        }
        (table, measured)
    }

    /// The supersampled reference's row (a time, no errors); returns its time.
    /// `measured` rows had a time before it.
    fn supersampled_row(
        &self,
        table: &mut Table,
        summary: &mut Vec<SummaryRow>,
        measured: usize,
    ) -> Timing {
        let samples_per_pixel = SUPERSAMPLING * SUPERSAMPLING;
        let supersampled = self.timings[measured];
        table.row(
            [
                vec![
                    format!("{samples_per_pixel}× supersampling (reference)"),
                    format!("{SUPERSAMPLING}×{SUPERSAMPLING} grid"),
                ],
                vec![String::new(); ERROR_COLUMNS.len() + 3],
                vec![supersampled.text()],
            ]
            .concat(),
        );
        summary.push(SummaryRow {
            trade: "6. anti-aliasing, step 9".into(),
            variant: format!("{samples_per_pixel}× supersampling (render only)"),
            error: None,
            quantity: String::new(),
            cost: Some(supersampled),
        });
        supersampled
    }
}

/// A measured way of sampling: its name, its errors at edges and its time.
type Measurement = (String, ImageError, Timing);

/// What the errors at edges and the times say, against one sample.
fn takeaway(measured: &[Measurement], supersampled: &Timing) -> String {
    let samples_per_pixel = SUPERSAMPLING * SUPERSAMPLING;
    let (none_name, none_edges, none_time) = measured[0].clone();
    let (best_name, best_edges, best_time) =
        measured.last().cloned().unwrap_or(measured[0].clone());
    format!(
        "At edges the error falls from a mean of {} codes ({none_name}) to {} ({best_name}), \
         which changes the frame time by {}; {samples_per_pixel}× supersampling changes it \
         by {} against one sample.",
        report::codes(none_edges.mean),
        report::codes(best_edges.mean),
        report::cost_change(&best_time, &none_time),
        report::cost_change(supersampled, &none_time),
    )
}
