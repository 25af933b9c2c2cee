//! Row 7, mesh density: the shader ball at several tessellations (xtask/src/ball, the
//! generator of the committed asset) against a very fine one: the silhouette and the
//! shading error against the triangle count and the frame time, and the coarsest
//! tessellation that stays within one code.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context as _, Result};
use common::{glow, Options};
use lab_render::Lab;
use xtask::ball::mesh::Mesh;
use xtask::ball::{self, Tessellation, DEFAULT_TESSELLATION};

use super::frames::{self, HEIGHT, WIDTH};
use super::images::{CodeImage, ImageError};
use super::report::{self, Section, SummaryRow, Table};
use super::targets::ColourFormat;
use super::timing::{self, Contender, Timing};

const STEP: usize = 9;
/// The same without the mirror reflection of the environment (step 8's addition).
const NO_MIRROR_STEP: usize = 7;

/// Segments around × rings per half turn, coarse to fine; the last is the reference.
const TESSELLATIONS: [(u32, u32); 11] = [
    (8, 4),
    (12, 6),
    (16, 8),
    (24, 12),
    (32, 16),
    (48, 24),
    (64, 32),
    (96, 48),
    (128, 64),
    (192, 96),
    (512, 256),
];

/// Two readings of "within one code", over the model's pixels (those covered in either
/// frame, so a silhouette that moved counts): on average, and for 99% of the pixels.
const CRITERIA: [&str; 2] = [
    "the mean error over the model's pixels is below 1 code",
    "99% of the model's pixels are within 1 code (p99 ≤ 1)",
];

/// Writes the ball at `tessellation` as OBJ + MTL beside a copy of its texture.
fn write_ball(dir: &Path, tessellation: Tessellation) -> Result<(PathBuf, usize)> {
    let folder = dir.join(format!(
        "ball-{}x{}",
        tessellation.segments, tessellation.rings
    ));
    std::fs::create_dir_all(&folder)?;
    let mesh = ball::shader_ball(tessellation);
    let command = "cargo xtask tradeoffs";
    let header = format!("Shader ball at {tessellation:?}, made by `{command}`.");
    let obj = folder.join("shader_ball.obj");
    std::fs::write(&obj, mesh.to_obj(&header, "shader_ball.mtl"))?;
    std::fs::write(folder.join("shader_ball.mtl"), ball::materials(command))?;
    let texture = lab_scene::assets::assets_dir().join("models/IndentC.png");
    std::fs::copy(&texture, folder.join("IndentC.png"))
        .with_context(|| format!("copying {}", texture.display()))?;
    let triangles = mesh.groups.iter().map(Mesh::triangle_count).sum();
    Ok((obj, triangles))
}

/// The lab of `step` on the ball at `obj`, seen exactly as the default ball is in
/// `default` (the step's lab): a coarser ball has a slightly smaller bounding box,
/// which would move the camera and the light.
fn lab_on(gl: &Arc<glow::Context>, step: usize, obj: &Path, default: &Lab) -> Result<Lab> {
    let options = Options {
        model: Some(obj.to_path_buf()),
        ..Options::with_size(WIDTH, HEIGHT)
    };
    let mut lab = Lab::new(gl, all_steps::step(step), &options)?;
    lab.settings = default.settings.clone();
    lab.model.data.aabb_min = default.model.data.aabb_min;
    lab.model.data.aabb_max = default.model.data.aabb_max;
    lab.messages.clear();
    Ok(lab)
}

struct Level {
    tessellation: Tessellation,
    triangles: usize,
    lab: Lab,
    image: CodeImage,
    no_mirror_image: CodeImage,
}

/// One tessellation's frames against the finest one's.
struct Compared {
    tessellation: Tessellation,
    triangles: usize,
    is_reference: bool,
    /// Pixels that are model in one frame and background in the other.
    silhouette: usize,
    /// Over the pixels that show the model in both frames.
    shading: ImageError,
    /// Over the pixels that show it in either.
    model: ImageError,
    all: ImageError,
    /// Step 7's frame (no mirror), over the model in either.
    no_mirror: ImageError,
    time: Timing,
}

/// What was measured: every tessellation, coarse to fine (the last is the reference).
pub struct MeshDensity {
    levels: Vec<Compared>,
}

pub fn measure(gl: &Arc<glow::Context>, frames_to_time: usize) -> Result<MeshDensity> {
    let dir = std::env::temp_dir().join(format!("shading-lab-tradeoffs-{}", std::process::id()));
    let default = frames::lab(gl, all_steps::step(STEP), None)?;
    let no_mirror_default = frames::lab(gl, all_steps::step(NO_MIRROR_STEP), None)?;
    let mut levels = Vec::new();
    for (segments, rings) in TESSELLATIONS {
        let tessellation = Tessellation { segments, rings };
        let (obj, triangles) = write_ball(&dir, tessellation)?;
        let mut lab = lab_on(gl, STEP, &obj, &default)?;
        let image = frames::render_exact(gl, &mut lab)?;
        let mut no_mirror = lab_on(gl, NO_MIRROR_STEP, &obj, &no_mirror_default)?;
        let no_mirror_image = frames::render_exact(gl, &mut no_mirror)?;
        levels.push(Level {
            tessellation,
            triangles,
            lab,
            image,
            no_mirror_image,
        });
    }
    let _ = std::fs::remove_dir_all(&dir);

    let timings = {
        let mut targets = Vec::new();
        let mut contenders: Vec<Contender> = Vec::new();
        for level in &mut levels {
            let (contender, target) = frames::contender(gl, &mut level.lab, ColourFormat::Srgb8)?;
            contenders.push(contender);
            targets.push(target);
        }
        let t = timing::time_in_turn(gl, &mut contenders, frames_to_time);
        drop(contenders);
        t
    };

    let covered = CodeImage::showing_model;
    let reference = &levels.last().expect("levels").image;
    let no_mirror_reference = &levels.last().expect("levels").no_mirror_image;
    let reference_covered = covered(reference);
    let mut compared = Vec::new();
    for (level, time) in levels.iter().zip(&timings) {
        let image_covered = covered(&level.image);
        let either: Vec<bool> = image_covered
            .iter()
            .zip(&reference_covered)
            .map(|(a, b)| *a || *b)
            .collect();
        let both: Vec<bool> = image_covered
            .iter()
            .zip(&reference_covered)
            .map(|(a, b)| *a && *b)
            .collect();
        let silhouette = image_covered
            .iter()
            .zip(&reference_covered)
            .filter(|(a, b)| a != b)
            .count();
        compared.push(Compared {
            tessellation: level.tessellation,
            triangles: level.triangles,
            is_reference: std::ptr::eq(&level.image, reference),
            silhouette,
            shading: ImageError::between(&level.image, reference, Some(&both)),
            model: ImageError::between(&level.image, reference, Some(&either)),
            all: ImageError::between(&level.image, reference, None),
            no_mirror: ImageError::between(
                &level.no_mirror_image,
                no_mirror_reference,
                Some(&either),
            ),
            time: *time,
        });
    }
    Ok(MeshDensity { levels: compared })
}

impl MeshDensity {
    /// The section, and the summary's rows.
    pub fn report(&self, summary: &mut Vec<SummaryRow>) -> Section {
        let (table, passing, candidates) = self.table(summary);
        let mut section = introduction();
        section.table(&table);
        section.takeaway = self.takeaway(&passing, &candidates);
        section
    }

    /// A row per tessellation (each also in the summary), with each coarser level's
    /// pass or fail by the three criteria and its errors for them.
    fn table(&self, summary: &mut Vec<SummaryRow>) -> (Table, Vec<[bool; 3]>, Vec<Candidate>) {
        let mut table = Table::new(&[
            "segments × rings",
            "triangles",
            "silhouette px",
            "model in both: mean",
            "p99",
            "max",
            "model in either: mean",
            "p99",
            "model px > 1 code",
            "PSNR, all pixels",
            "step 7 (no mirror), model: mean",
            "p99",
            "ms / frame",
        ]);
        let mut passing = Vec::new();
        let mut candidates = Vec::new();
        for level in &self.levels {
            let Compared {
                silhouette,
                shading,
                model,
                all,
                no_mirror,
                time,
                is_reference,
                ..
            } = *level;
            let Tessellation { segments, rings } = level.tessellation;
            let mut name = format!("{segments} × {rings}");
            if level.tessellation == DEFAULT_TESSELLATION {
                name += " (the asset)";
            }
            if is_reference {
                name += " (reference)";
            }
            if !is_reference {
                passing.push([model.mean < 1.0, model.p99 <= 1.0, no_mirror.p99 <= 1.0]);
                candidates.push((
                    name.clone(),
                    level.triangles,
                    [model, model, no_mirror],
                    time,
                ));
            }
            table.row(vec![
                name.clone(),
                level.triangles.to_string(),
                silhouette.to_string(),
                report::codes(shading.mean),
                report::codes(shading.p99),
                report::codes(shading.max),
                report::codes(model.mean),
                report::codes(model.p99),
                report::percent(model.over_one_code),
                report::psnr(all.psnr),
                report::codes(no_mirror.mean),
                report::codes(no_mirror.p99),
                time.text(),
            ]);
            summary.push(SummaryRow {
                trade: "7. mesh density, step 9".into(),
                variant: format!("{name}, {} triangles", level.triangles),
                error: (!is_reference).then_some(all),
                quantity: format!("{silhouette} silhouette px"),
                cost: Some(time),
            });
        }
        (table, passing, candidates)
    }

    /// The coarsest tessellation within one code by each criterion, and the times.
    fn takeaway(&self, passing: &[[bool; 3]], candidates: &[Candidate]) -> String {
        // For each criterion, the coarsest level from which every finer one also passes.
        let coarsest_within = [0, 1, 2].map(|c| {
            let last_failing = passing.iter().rposition(|p| !p[c]);
            let first = last_failing.map_or(0, |i| i + 1);
            candidates.get(first).cloned()
        });
        let default_time = (self.levels.iter())
            .find(|l| l.tessellation == DEFAULT_TESSELLATION)
            .map(|l| l.time)
            .unwrap_or_default();
        let reference_triangles = self.levels.last().map_or(0, |l| l.triangles);
        let reference_time = self.levels.last().map(|l| l.time).unwrap_or_default();

        let label = ["a", "b", "c"];
        let verdict = |c: usize| match &coarsest_within[c] {
            Some((name, triangles, errors, time)) => format!(
                "by ({}) it is {name}, {triangles} triangles (mean {}, p99 {} codes){}",
                label[c],
                report::codes(errors[c].mean),
                report::codes(errors[c].p99),
                if c < 2 {
                    format!(", drawn in {}", timing::ms(time.median))
                } else {
                    String::new()
                },
            ),
            None => format!("by ({}) none coarser than the reference passes", label[c]),
        };
        format!(
            "The coarsest ball within one code of the {reference_triangles}-triangle reference: \
         {}; {}; {}. The asset's {} × {} draws in {} and the reference in {}: model only what \
         the scene requires.",
            verdict(0),
            verdict(1),
            verdict(2),
            DEFAULT_TESSELLATION.segments,
            DEFAULT_TESSELLATION.rings,
            timing::ms(default_time.median),
            timing::ms(reference_time.median),
        )
    }
}

/// A tessellation coarser than the reference: its name, its triangles, its errors by
/// criteria (a), (b) and (c), and its time.
type Candidate = (String, usize, [ImageError; 3], Timing);

/// The section's title, what it measures, and the criteria.
fn introduction() -> Section {
    let mut section = Section::new(
        "7. Mesh density",
        "The shader ball is a mesh: its spheres are polygons with smooth normals. Fewer \
     triangles draw faster; too few show a polygonal silhouette and a distorted \
     highlight. The ball is rebuilt by its generator (`xtask/src/ball`) at each \
     tessellation, loaded as an OBJ, and step 9 is drawn with the default ball's camera \
     and light. The reference is the finest tessellation. *silhouette px*: pixels that \
     are model in one frame and background in the other; *model in both*: the pixels \
     that show the model in both frames (this includes the outlines inside the model, \
     such as the window's edge in front of the inner sphere, which move too); *model in \
     either*: also the silhouette pixels.",
    );
    section.paragraph(format!(
        "Two criteria for \"within one code\": (a) {}; (b) {}. Each names the coarsest \
     tessellation from which every finer one also passes; (c) is (b) for step \
     {NO_MIRROR_STEP}, the same scene without the mirror reflection, which follows the \
     interpolated normal and so shows the facets most.",
        CRITERIA[0], CRITERIA[1]
    ));
    section
}
