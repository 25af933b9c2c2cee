//! Row 1, output encoding: GL's exact sRGB encode (`FRAMEBUFFER_SRGB` into an SRGB8
//! target, what the lab does) against the shader's own `pow(c, 1/2.2)` into a linear
//! RGBA8 target (the mega-racer code) and against no encoding at all.

use std::sync::Arc;

use anyhow::Result;
use common::glow;
use lab_scene::settings::CLEAR_COLOUR;
use xtask::tradeoffs_math::{encode_error, gamma22_encode, linear_to_srgb, no_encode, EncodeError};

use super::frames::{self, HEIGHT, WIDTH};
use super::images::{CodeImage, ImageError};
use super::references::References;
use super::report::{self, Section, SummaryRow, Table, ERROR_COLUMNS};
use super::targets::ColourFormat;
use super::timing::{self, Timing};

const STEP: usize = 9;

/// An encode: its name, the target format it stores into and the curve it stores.
type Variant = (&'static str, ColourFormat, fn(f64) -> f64);

/// The encodes compared.
const VARIANTS: [Variant; 3] = [
    (
        "FRAMEBUFFER_SRGB, SRGB8 target (the lab)",
        ColourFormat::Srgb8,
        linear_to_srgb,
    ),
    (
        "pow(c, 1/2.2) in the shader, RGBA8 target",
        ColourFormat::Unorm8,
        gamma22_encode,
    ),
    ("no encoding, RGBA8 target", ColourFormat::Unorm8, no_encode),
];

/// What was measured, one entry per variant, in the order of [`VARIANTS`].
pub struct Encoding {
    /// The encode curve against the exact sRGB curve, in f64.
    curves: Vec<EncodeError>,
    /// The frame against the reference: on the model, and on the background.
    errors: Vec<(ImageError, ImageError)>,
    timings: Vec<Timing>,
}

pub fn measure(
    gl: &Arc<glow::Context>,
    references: &References,
    frames_to_time: usize,
) -> Result<Encoding> {
    let step = || all_steps::step(STEP);
    let mut exact = frames::lab(gl, step(), None)?;
    // The sRGB appendix's figure of step 9: the lab's shader with pow(c, 1/2.2) added.
    let pow_shader = lab_render::figures::folder(&step()).map(|f| f.join("srgb-twice.glsl"));
    let mut gamma = frames::lab(gl, step(), pow_shader)?;
    let mut none = frames::lab(gl, step(), None)?;
    let curves = VARIANTS.map(|(_, _, curve)| encode_error(curve)).to_vec();

    // The reference is what an exact encode stores: the f64 frame's codes, rounded.
    let reference = references.step(STEP).rounded();
    let model = references.interior_model();
    let background: Vec<bool> = (references.interior.iter().zip(&references.covered))
        .map(|(&i, &c)| i && !c)
        .collect();
    let mut errors = Vec::new();
    for (lab, (_, format, _)) in [&mut exact, &mut gamma, &mut none]
        .into_iter()
        .zip(&VARIANTS)
    {
        let image: CodeImage = frames::render(gl, lab, *format, WIDTH, HEIGHT)?;
        errors.push((
            ImageError::between(&image, &reference, Some(&model)),
            ImageError::between(&image, &reference, Some(&background)),
        ));
    }

    let timings = {
        let (a, _ta) = frames::contender(gl, &mut exact, ColourFormat::Srgb8)?;
        let (b, _tb) = frames::contender(gl, &mut gamma, ColourFormat::Unorm8)?;
        let (c, _tc) = frames::contender(gl, &mut none, ColourFormat::Unorm8)?;
        timing::time_in_turn(gl, &mut [a, b, c], frames_to_time)
    };
    Ok(Encoding {
        curves,
        errors,
        timings,
    })
}

impl Encoding {
    /// The section, and the summary's rows.
    pub fn report(&self, summary: &mut Vec<SummaryRow>) -> Section {
        let Encoding {
            curves,
            errors,
            timings,
        } = self;
        let mut section = Section::new(
            "1. Output encoding",
            &format!("The shaders compute linear light; a display expects sRGB codes. The lab turns on \
             `GL_FRAMEBUFFER_SRGB`, so GL encodes each value with the exact piecewise sRGB curve \
             as it is stored in the SRGB8 framebuffer. The mega-racer code instead writes \
             `pow(c, 1/2.2)` from the shader into a linear RGBA8 target \
             (`step09_emissive/figures/srgb-twice.glsl`); without either, linear values go \
             to the screen as they are. Step {STEP} at {WIDTH}×{HEIGHT}; the reference is the f64 reference \
             frame encoded exactly and rounded to 8 bits. Errors are over the model's interior \
             pixels; the background is the clear colour, which `Lab::render` sets as a linear \
             value, so it is only encoded where GL encodes."),
        );
        let mut curve = Table::new(&[
            "encode",
            "curve error, max (codes)",
            "at linear value",
            "curve error, mean over the 256 codes",
        ]);
        let mut image = Table::new(
            &[
                &["encode"][..],
                &ERROR_COLUMNS[..],
                &["background codes off", "ms / frame"],
            ]
            .concat(),
        );
        for (i, (name, _, _)) in VARIANTS.iter().enumerate() {
            let curve_error = &curves[i];
            curve.row(vec![
                name.to_string(),
                report::codes(curve_error.max_codes),
                report::number(curve_error.worst_linear),
                report::codes(curve_error.mean_codes_over_codes),
            ]);
            let (model_error, background_error) = &errors[i];
            let mut cells = vec![name.to_string()];
            cells.extend(report::error_cells(model_error));
            cells.push(report::codes(background_error.max));
            cells.push(timings[i].text());
            image.row(cells);
            summary.push(SummaryRow {
                trade: "1. output encoding".into(),
                variant: name.to_string(),
                error: Some(*model_error),
                quantity: format!("curve max {} codes", report::codes(curve_error.max_codes)),
                cost: Some(timings[i]),
            });
        }
        section.paragraph("The encode curves against the exact sRGB curve, computed in f64:");
        section.table(&curve);
        section.paragraph("The frames against the reference (codes):");
        section.table(&image);
        section.paragraph(clear_colour_note());
        let (gamma_error, none_error) = (&errors[1].0, &errors[2].0);
        section.takeaway = format!(
            "`pow(c, 1/2.2)` is off by up to {} codes (mean {}) on the model, most in the \
             darks, and changes the frame time against the exact encode by {}; no encoding is \
             off by up to {} codes (mean {}), at {}.",
            report::codes(gamma_error.max),
            report::codes(gamma_error.mean),
            report::cost_change(&timings[1], &timings[0]),
            report::codes(none_error.max),
            report::codes(none_error.mean),
            report::cost_change(&timings[2], &timings[0]),
        );
        section
    }
}

/// How the clear colour is stored with the exact encode and with none.
fn clear_colour_note() -> String {
    let clear_codes = |f: fn(f64) -> f64| {
        CLEAR_COLOUR
            .to_array()
            .map(|c| (255.0 * f(c as f64)).round() as u8)
    };
    format!(
        "The clear colour {} is stored as {:?} by the exact encode and as {:?} unencoded; a \
         program that encodes in its shader must encode its clear colour too.",
        CLEAR_COLOUR,
        clear_codes(linear_to_srgb),
        clear_codes(no_encode)
    )
}
