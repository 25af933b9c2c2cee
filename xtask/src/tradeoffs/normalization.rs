//! Row 3, Blinn-Phong normalization: none (step 5), the lab's (s + 2) / 2 (step 6) and
//! the exact normalization of the Blinn-Phong BRDF: the energy the specular term
//! reflects over exponents 1 to 2000, in f64, and the image error of step 6.

use std::sync::Arc;

use anyhow::Result;
use common::glow;
use xtask::tradeoffs_math::{specular_energy_at_normal_incidence, Normalization};

use super::frames::{self, variant_shader};
use super::images::ImageError;
use super::report::{self, Section, SummaryRow, Table, ERROR_COLUMNS};
use super::targets::ColourFormat;
use super::timing::{self, Timing};

/// The exponents of the shader ball's materials (feet, inner sphere, gold), the MTL
/// default, and the ends of the lab's slider.
const SHOWN_EXPONENTS: [f64; 6] = [1.0, 5.0, 22.0, 55.0, 500.0, 2000.0];

const DERIVATION: &str = "**Convention.** The lab's BRDFs carry no 1/π: its Lambert term is \
    `incomingLight * materialDiffuse`, which reflects a share ρ of the light when the BRDF \
    is ρ/π. So a lab factor c is π times a physical one, and the share of the light arriving \
    along the normal that the specular term `c · pow(n·h, s)` reflects is \
    E(c, s) = (1/π) ∫ c (n·h)^s cos θo dωo over the hemisphere. With the light along the \
    normal, the half vector is halfway to the outgoing direction, n·h = cos(θo/2), and \
    u = cos(θo/2) (cos θo = 2u² − 1, sin θo dθo = 4u du) gives \
    E = 2c · 4(2^(−s/2) + s)/((s + 2)(s + 4)). \"Exact\" is the c that makes E = 1: \
    c = (s + 2)(s + 4)/(8(2^(−s/2) + s)), π times the exact normalization of the \
    Blinn-Phong BRDF for light at normal incidence derived by Fabian Giesen (\"The Blinn-Phong normalization zoo\", 2009); (s + 8)/8 is its usual \
    approximation (Akenine-Möller et al., *Real-Time Rendering*). The lab's (s + 2)/2 is π \
    times (s + 2)/(2π), which normalizes the half-vector distribution \
    (∫ D(h)(n·h) dωh = 1), not the BRDF over outgoing directions, whose solid angle is \
    larger than that of the half vectors (dωo = 4 (v·h) dωh): so it reflects more light \
    than arrives, the more so the tighter the lobe. The energies below are integrated \
    numerically (Simpson's rule over θo) and agree with the closed form; Fresnel is 1.";

/// The energy one factor's specular term reflects at normal incidence.
struct Energy {
    normalization: Normalization,
    /// At each of [`SHOWN_EXPONENTS`].
    shown: [f64; 6],
    /// The largest |E − 1| over the slider's exponents, and where.
    worst: f64,
    worst_s: f64,
}

/// What was measured: the energies in f64, and step 6's frame with no factor, the
/// lab's and the exact one.
pub struct Normalizations {
    energies: Vec<Energy>,
    /// No factor and the lab's, against the exact factor's frame.
    errors: [ImageError; 2],
    /// No factor, the lab's, exact.
    timings: Vec<Timing>,
}

fn energy(normalization: Normalization) -> Energy {
    let e = |s: f64| specular_energy_at_normal_incidence(normalization.factor(s), s);
    // Every integer exponent of the lab's slider.
    let (mut worst, mut worst_s) = (0.0f64, 1.0);
    for s in 1..=2000 {
        let error = (e(s as f64) - 1.0).abs();
        if error > worst {
            (worst, worst_s) = (error, s as f64);
        }
    }
    Energy {
        normalization,
        shown: SHOWN_EXPONENTS.map(e),
        worst,
        worst_s,
    }
}

pub fn measure(gl: &Arc<glow::Context>, frames_to_time: usize) -> Result<Normalizations> {
    let energies = Normalization::ALL.map(energy).into();

    // The image of step 6 with each factor, against the exact one.
    let step = || all_steps::step(6);
    let step5_shader = all_steps::step(5).fragment_shader;
    let mut none = frames::lab(gl, step(), Some(step5_shader))?;
    let mut lab = frames::lab(gl, step(), None)?;
    let mut exact = frames::lab(
        gl,
        step(),
        Some(variant_shader("normalization_exact_step06.glsl")),
    )?;
    let reference = frames::render_exact(gl, &mut exact)?;
    let model = Some(reference.showing_model());
    let errors = [
        ImageError::between(
            &frames::render_exact(gl, &mut none)?,
            &reference,
            model.as_deref(),
        ),
        ImageError::between(
            &frames::render_exact(gl, &mut lab)?,
            &reference,
            model.as_deref(),
        ),
    ];
    let timings = {
        let (a, _ta) = frames::contender(gl, &mut none, ColourFormat::Srgb8)?;
        let (b, _tb) = frames::contender(gl, &mut lab, ColourFormat::Srgb8)?;
        let (c, _tc) = frames::contender(gl, &mut exact, ColourFormat::Srgb8)?;
        timing::time_in_turn(gl, &mut [a, b, c], frames_to_time)
    };
    Ok(Normalizations {
        energies,
        errors,
        timings,
    })
}

impl Normalizations {
    /// The section, and the summary's rows.
    pub fn report(&self, summary: &mut Vec<SummaryRow>) -> Section {
        let Normalizations {
            energies,
            errors,
            timings,
        } = self;
        let mut section = Section::new(
            "3. Blinn-Phong normalization",
            "Step 5's highlight is `pow(n·h, s)`; step 6 multiplies it by (s + 2)/2 so that a \
             tighter highlight is brighter. The alternatives: no factor (step 5's shader with \
             step 6's setup) and the exact normalization \
             (`xtask/shaders/tradeoffs/normalization_exact_step06.glsl`).",
        );
        section.paragraph(DERIVATION);

        let energy = energy_table(energies);
        section
            .paragraph("The share E of the light the specular term reflects at normal incidence:");
        section.table(&energy);

        let worst_energy: Vec<f64> = energies.iter().map(|e| e.worst).collect();
        let mut images =
            Table::new(&[&["factor"][..], &ERROR_COLUMNS[..], &["ms / frame"]].concat());
        let names = [
            "none (step 5's shader)",
            "(s+2)/2 (the lab, step 6)",
            "exact (reference)",
        ];
        let energy_index = [0, 1, 3];
        for i in 0..3 {
            let mut cells = vec![names[i].to_string()];
            match errors.get(i) {
                Some(e) => cells.extend(report::error_cells(e)),
                None => cells.extend(["–"; 5].map(String::from)),
            }
            cells.push(timings[i].text());
            images.row(cells);
            summary.push(SummaryRow {
                trade: "3. normalization, step 6".into(),
                variant: names[i].into(),
                error: errors.get(i).copied(),
                quantity: format!(
                    "max |E − 1| {}",
                    report::number(worst_energy[energy_index[i]])
                ),
                cost: Some(timings[i]),
            });
        }
        section.paragraph(
            "Step 6's frame with each factor against the exact one (the model's pixels, codes):",
        );
        section.table(&images);
        section.takeaway = format!(
            "The lab's (s+2)/2 reflects up to {}× the light that arrives (max |E − 1| = {}), \
             no factor loses up to {} of it; on step 6's frame the lab's factor is off by up to \
             {} codes (mean {}) and no factor by up to {} (mean {}). The exact factor changes \
             the frame time by {}.",
            report::number(1.0 + worst_energy[1]),
            report::number(worst_energy[1]),
            report::percent(worst_energy[0]),
            report::codes(errors[1].max),
            report::codes(errors[1].mean),
            report::codes(errors[0].max),
            report::codes(errors[0].mean),
            report::cost_change(&timings[2], &timings[1]),
        );
        section
    }
}

/// The share of the light each factor's specular term reflects, at a few exponents and
/// at its worst.
fn energy_table(energies: &[Energy]) -> Table {
    let mut energy = Table::new(
        &[
            &["factor"][..],
            &SHOWN_EXPONENTS
                .map(|s| format!("E at s = {s}"))
                .iter()
                .map(String::as_str)
                .collect::<Vec<_>>()[..],
            &["max |E − 1|, s = 1…2000 (at s)"][..],
        ]
        .concat(),
    );
    for e in energies {
        let mut cells = vec![format!("`{}`", e.normalization.formula())];
        cells.extend(e.shown.map(|e| format!("{e:.4}")));
        cells.push(format!("{} (s = {})", report::number(e.worst), e.worst_s));
        energy.row(cells);
    }
    energy
}
