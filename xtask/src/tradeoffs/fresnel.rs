//! Row 2, Fresnel: Schlick's approximation (the lab, §7) against the Fresnel
//! equations, for the lab's gold (Johnson and Christy's complex index per channel) and
//! for a dielectric of index 1.5: the reflectance over the angle, in f64, and the
//! image error of steps 7 and 9 on the gold sphere.

use std::sync::Arc;

use anyhow::Result;
use common::glam::Vec3;
use common::{glow, Frame, Step};
use lab_render::Lab;
use xtask::tradeoffs_math::{
    curve_error_over_angle, fresnel_exact, normal_incidence_reflectance, schlick, ComplexIor,
    CurveError, DIELECTRIC_IOR, GOLD_IOR, GOLD_WAVELENGTHS_NM,
};

use super::frames::{self, variant_shader};
use super::images::ImageError;
use super::references::References;
use super::report::{self, Section, SummaryRow, Table, ERROR_COLUMNS};
use super::targets::ColourFormat;
use super::timing::{self, Timing};

/// Sets the exact variant's index of refraction, after the step's own uniforms.
fn ior_uniforms<const STEP: usize, const GOLD: bool>(frame: &mut Frame) {
    if STEP >= 8 {
        // Steps 8 and 9 bind the cube map; step 9's setup does it for both.
        (all_steps::step(9).set_uniforms)(frame);
    }
    let ior = if GOLD { GOLD_IOR } else { [DIELECTRIC_IOR; 3] };
    frame.set_uniform("fresnelIorN", Vec3::from_array(ior.map(|c| c.n as f32)));
    frame.set_uniform("fresnelIorK", Vec3::from_array(ior.map(|c| c.k as f32)));
}

fn exact_step(step: usize, gold: bool) -> Step {
    let set_uniforms: fn(&mut Frame) = match (step, gold) {
        (7, true) => ior_uniforms::<7, true>,
        (7, false) => ior_uniforms::<7, false>,
        (_, true) => ior_uniforms::<9, true>,
        (_, false) => ior_uniforms::<9, false>,
    };
    Step {
        set_uniforms,
        ..all_steps::step(step)
    }
}

fn set_gold_specular(lab: &mut Lab, specular: [f64; 3]) {
    let material = lab.settings.materials.get_mut("main_sphere");
    material.expect("the shader ball's gold").specular =
        Vec3::from_array(specular.map(|c| c as f32));
}

struct Variant {
    name: String,
    lab: Lab,
}

fn variants(gl: &Arc<glow::Context>, step: usize) -> Result<(Vec<Variant>, Vec<Variant>)> {
    let shader = || Some(variant_shader(&format!("fresnel_exact_step{step:02}.glsl")));
    let gold_r0 = GOLD_IOR.map(normal_incidence_reflectance);
    let glass_r0 = normal_incidence_reflectance(DIELECTRIC_IOR);
    let lab = frames::lab(gl, all_steps::step(step), None)?;
    let ks = lab.settings.materials["main_sphere"].specular;
    let mut from_ior = frames::lab(gl, all_steps::step(step), None)?;
    set_gold_specular(&mut from_ior, gold_r0);
    let mut glass_schlick = frames::lab(gl, all_steps::step(step), None)?;
    set_gold_specular(&mut glass_schlick, [glass_r0; 3]);
    let gold = vec![
        Variant {
            name: format!(
                "Schlick, r0 = Ks = {} (the lab)",
                vector(ks.as_dvec3().to_array())
            ),
            lab,
        },
        Variant {
            name: format!("Schlick, r0 from the index = {}", vector(gold_r0)),
            lab: from_ior,
        },
        Variant {
            name: "Fresnel equations (reference)".into(),
            lab: frames::lab(gl, exact_step(step, true), shader())?,
        },
    ];
    let glass = vec![
        Variant {
            name: format!("Schlick, r0 = {}", report::number(glass_r0)),
            lab: glass_schlick,
        },
        Variant {
            name: "Fresnel equations (reference)".into(),
            lab: frames::lab(gl, exact_step(step, false), shader())?,
        },
    ];
    Ok((gold, glass))
}

fn vector(v: [f64; 3]) -> String {
    format!("({:.2}, {:.2}, {:.2})", v[0], v[1], v[2])
}

/// Schlick's reflectance against the Fresnel equations' over the angle of incidence:
/// the largest error of the three channels, and the mean over angle and channels.
struct Curve {
    surface: &'static str,
    r0_name: &'static str,
    worst: CurveError,
    mean: f64,
}

/// One approximation's frame against the frame with the Fresnel equations.
struct Compared {
    step: usize,
    surface: &'static str,
    variant: String,
    /// Which of [`Fresnel::curves`] it stands for.
    curve: usize,
    error: ImageError,
}

/// What was measured: the curves in f64, steps 7 and 9's frames, and per step the time
/// of Schlick (the lab) and of the equations.
pub struct Fresnel {
    curves: [Curve; 3],
    images: Vec<Compared>,
    costs: Vec<(usize, Vec<Timing>)>,
}

fn curve(
    surface: &'static str,
    r0_name: &'static str,
    r0: [f64; 3],
    ior: [ComplexIor; 3],
) -> Curve {
    let errors: Vec<_> = (0..3)
        .map(|c| curve_error_over_angle(|x| schlick(r0[c], x), |x| fresnel_exact(x, ior[c])))
        .collect();
    let worst = errors
        .iter()
        .copied()
        .max_by(|a, b| a.max.total_cmp(&b.max))
        .unwrap();
    let mean = errors.iter().map(|e| e.mean).sum::<f64>() / 3.0;
    Curve {
        surface,
        r0_name,
        worst,
        mean,
    }
}

pub fn measure(
    gl: &Arc<glow::Context>,
    references: &References,
    frames_to_time: usize,
) -> Result<Fresnel> {
    // The reflectance over the angle of incidence, 0° to 90° in 0.01° steps. The lab's
    // r0 is the gold's specular colour (with a white specular map).
    let lab = frames::lab(gl, all_steps::step(7), None)?;
    let lab_r0 = lab.settings.materials["main_sphere"]
        .specular
        .as_dvec3()
        .to_array();
    drop(lab);
    let gold_r0 = GOLD_IOR.map(normal_incidence_reflectance);
    let glass_r0 = normal_incidence_reflectance(DIELECTRIC_IOR);
    let curves = [
        curve("gold", "Ks of the lab", lab_r0, GOLD_IOR),
        curve("gold", "from (n, k)", gold_r0, GOLD_IOR),
        curve("n = 1.5", "0.04", [glass_r0; 3], [DIELECTRIC_IOR; 3]),
    ];

    let gold_pixels = references.interior_gold();
    let mut images = Vec::new();
    let mut costs = Vec::new();
    for step in [7, 9] {
        let (mut gold, mut glass) = variants(gl, step)?;
        for (surface, list) in [("gold", &mut gold), ("n = 1.5", &mut glass)] {
            // The last variant of each list is the reference.
            let (reference_variant, approximations) = list.split_last_mut().unwrap();
            let reference = frames::render_exact(gl, &mut reference_variant.lab)?;
            for (i, variant) in approximations.iter_mut().enumerate() {
                let image = frames::render_exact(gl, &mut variant.lab)?;
                images.push(Compared {
                    step,
                    surface,
                    variant: variant.name.clone(),
                    curve: match (surface, i) {
                        ("gold", 0) => 0,
                        ("gold", _) => 1,
                        _ => 2,
                    },
                    error: ImageError::between(&image, &reference, Some(&gold_pixels)),
                });
            }
        }
        // The cost: Schlick against the equations (the index does not change the cost).
        let (schlick_lab, rest) = gold.split_at_mut(1);
        let exact_lab = &mut rest[1].lab;
        let (a, _ta) = frames::contender(gl, &mut schlick_lab[0].lab, ColourFormat::Srgb8)?;
        let (b, _tb) = frames::contender(gl, exact_lab, ColourFormat::Srgb8)?;
        let t = timing::time_in_turn(gl, &mut [a, b], frames_to_time);
        costs.push((step, t));
    }
    Ok(Fresnel {
        curves,
        images,
        costs,
    })
}

impl Fresnel {
    /// The section, and the summary's rows.
    pub fn report(&self, summary: &mut Vec<SummaryRow>) -> Section {
        let mut section = Section::new(
            "2. Fresnel: Schlick's approximation or the Fresnel equations",
            "Step 7 weights the highlight, and step 8 the reflection, with Schlick's \
             approximation r0 + (1 − r0)(1 − cos θ)⁵, taking r0 from the material's specular \
             colour. The exact alternative is the Fresnel equations for unpolarised light on a \
             surface of complex index of refraction n + ik \
             (`xtask/shaders/tradeoffs/fresnel_exact_step07.glsl`, `…_step09.glsl`). Gold: \
             Johnson and Christy (1972) as tabulated on refractiveindex.info, at the entries \
             nearest 650, 550 and 450 nm, not checked against the table here (check before quoting). \
             The dielectric is n = 1.5. Image errors are over the gold sphere's interior pixels \
             (the exact variant gives every material the same index, so only the gold's \
             pixels are compared), against the frame with the Fresnel equations.",
        );
        section.paragraph("Gold's index of refraction:");
        section.table(&gold_table());

        section.paragraph(
            "Reflectance error of Schlick against the Fresnel equations over the angle of \
             incidence (the largest of the three channels, and the mean over angle and channels):",
        );
        section.table(&self.curves_table());

        let images = self.images_table(summary);
        let step9_cost = self.costs.iter().find(|(step, _)| *step == 9);
        if let Some((_, t)) = step9_cost {
            summary.push(SummaryRow {
                trade: "2. Fresnel, step 9".into(),
                variant: "Fresnel equations (reference)".into(),
                error: None,
                quantity: String::new(),
                cost: Some(t[1]),
            });
            let step9_gold = self.images.iter().find(|c| c.step == 9 && c.curve == 0);
            section.takeaway = takeaway(
                step9_gold.map(|c| c.error),
                self.curves[0].worst.max,
                self.curves[1].worst.max,
                self.curves[2].worst.max,
                t,
            );
        }
        section.paragraph("The frames against the frame with the Fresnel equations (codes):");
        section.table(&images);
        section.paragraph("The cost:");
        section.table(&self.timings_table());
        section
    }

    /// Schlick's curves against the Fresnel equations, a row per surface.
    fn curves_table(&self) -> Table {
        let mut curves = Table::new(&["surface", "Schlick's r0", "max |ΔR| (at θ)", "mean |ΔR|"]);
        for c in &self.curves {
            curves.row(vec![
                c.surface.into(),
                c.r0_name.into(),
                format!(
                    "{} ({:.1}°)",
                    report::number(c.worst.max),
                    c.worst.worst_angle_deg
                ),
                report::number(c.mean),
            ]);
        }
        curves
    }

    /// The frames' errors, a row per step and variant; step 9's rows go in the summary.
    fn images_table(&self, summary: &mut Vec<SummaryRow>) -> Table {
        let step9_cost = self.costs.iter().find(|(step, _)| *step == 9);
        let mut images =
            Table::new(&[&["step", "surface", "Fresnel"][..], &ERROR_COLUMNS[..]].concat());
        for compared in &self.images {
            let mut cells = vec![
                compared.step.to_string(),
                compared.surface.into(),
                compared.variant.clone(),
            ];
            cells.extend(report::error_cells(&compared.error));
            images.row(cells);
            if compared.step == 9 {
                let curve = self.curves[compared.curve].worst.max;
                summary.push(SummaryRow {
                    trade: format!("2. Fresnel, {}, step 9", compared.surface),
                    variant: compared.variant.clone(),
                    error: Some(compared.error),
                    quantity: format!("max |ΔR| {}", report::number(curve)),
                    cost: step9_cost.map(|(_, t)| t[0]),
                });
            }
        }
        images
    }

    /// Each step's frame time with Schlick and with the Fresnel equations.
    fn timings_table(&self) -> Table {
        let mut timings_table = Table::new(&["step", "Fresnel", "ms / frame", "against Schlick"]);
        for (step, t) in &self.costs {
            timings_table.row(vec![
                step.to_string(),
                "Schlick (the lab)".into(),
                t[0].text(),
                "".into(),
            ]);
            timings_table.row(vec![
                step.to_string(),
                "Fresnel equations".into(),
                t[1].text(),
                report::cost_change(&t[1], &t[0]),
            ]);
        }
        timings_table
    }
}

/// Gold's index of refraction per channel, and the r0 it gives.
fn gold_table() -> Table {
    let mut indices = Table::new(&["channel", "λ (nm)", "n", "k", "r0 from (n, k)"]);
    for (c, name) in ["red", "green", "blue"].iter().enumerate() {
        let ior = GOLD_IOR[c];
        indices.row(vec![
            name.to_string(),
            format!("{:.1}", GOLD_WAVELENGTHS_NM[c]),
            format!("{}", ior.n),
            format!("{}", ior.k),
            report::number(normal_incidence_reflectance(ior)),
        ]);
    }
    indices
}

fn takeaway(
    step9_gold: Option<ImageError>,
    gold_lab_curve: f64,
    gold_ior_curve: f64,
    glass_curve: f64,
    timings: &[timing::Timing],
) -> String {
    let e = step9_gold.unwrap_or_default();
    format!(
        "Schlick is within {} in reflectance of the Fresnel equations for glass and {} for \
         gold given r0 from its index; with the lab's r0 (its specular colour) gold is off \
         by up to {}, which on step 9's gold is {} codes at most (mean {}){}. The equations \
         change the frame time by {}.",
        report::number(glass_curve),
        report::number(gold_ior_curve),
        report::number(gold_lab_curve),
        report::codes(e.max),
        report::codes(e.mean),
        if gold_ior_curve < 0.25 * gold_lab_curve {
            ": most of the error is in the lab's r0, not in Schlick's approximation"
        } else {
            ""
        },
        report::cost_change(&timings[1], &timings[0]),
    )
}
