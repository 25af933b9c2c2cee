//! "One pixel, term by term": each step's page marks one pixel of its default view and
//! lists the step's quantities there, from the reference, in the shader's order (the
//! lab's Part 1: "the goal of it all is computing the colour for a single pixel").

use anyhow::Result;
use lab_check::probe::{reference_lines, reference_scene, TextureCache};
use lab_render::Lab;
use reference::pixel::Seen;
use reference::sampling::srgb_code;
use reference::scene::Surface;
use reference::shading::Value;

/// How far from a surface's edge the chosen pixel is, in pixels: its neighbours see the
/// same surface, so the pixel is not a blend of two.
pub const MARGIN: i64 = 2;

/// The rule, in the page's words, for step `number`.
pub fn rule(number: usize) -> String {
    let what = match number {
        0 | 1 => "the brightest pixel".to_string(),
        n => format!(
            "the pixel this step's image brightens most over step {}'s, in any channel \
             (on a tie the brighter, so the brightest where the step only darkens)",
            n - 1
        ),
    };
    format!("{what}, among those of an opaque surface of the model {MARGIN} pixels or more from its edges")
}

/// One quantity of the table: `name = value` as `--probe` prints it.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub name: String,
    pub value: String,
    /// For a colour: its 8-bit sRGB code, for a swatch.
    pub swatch: Option<[u8; 3]>,
}

/// The marked pixel of a page and the step's quantities there.
#[derive(Clone, Debug)]
pub struct OnePixel {
    /// In the page's image, origin top-left.
    pub x: u32,
    pub y: u32,
    /// The rule that chose it, in words.
    pub rule: String,
    /// The surface, its inputs, the shader's local variables and `fragmentColor`.
    pub rows: Vec<Row>,
    /// What the GPU drew there, as in the page's image.
    pub screen: [u8; 3],
}

impl OnePixel {
    /// The rows that are the shader's own local variables (not its inputs or output).
    pub fn terms(&self) -> impl Iterator<Item = &Row> {
        let inputs = [
            "pixel",
            "material",
            "note",
            "v2f_viewSpaceNormal",
            "length(v2f_viewSpaceNormal)",
            "v2f_viewSpacePosition",
            "v2f_texCoord",
            "fragmentColor",
        ];
        (self.rows.iter()).filter(move |r| !inputs.contains(&r.name.as_str()))
    }
}

/// Chooses the page's pixel by [`rule`] in `image` (the lab's frame) against the
/// previous step's image, and computes the step's terms there. None when no pixel of the
/// model qualifies.
pub fn one_pixel(
    lab: &Lab,
    image: &image::RgbImage,
    previous: Option<&image::RgbImage>,
) -> Result<Option<OnePixel>> {
    let (width, height) = image.dimensions();
    let mut scene = reference_scene(&lab.model.data, &lab.settings, width, height);
    let coverage = scene.coverage();
    // Per pixel, the opaque model surface it sees, if any.
    let surface_at = |x: i64, y: i64| -> Option<usize> {
        let hit = coverage.at(x, y)?;
        let surface = scene.triangle_surfaces[hit.triangle];
        match &scene.surfaces[surface] {
            Surface::Shaded {
                transparent: false, ..
            } => Some(surface),
            _ => None,
        }
    };
    let luma = |p: &image::Rgb<u8>| p.0.iter().map(|&c| c as u32).sum::<u32>();
    let mut best: Option<((u32, u32), u32, u32)> = None;
    for (x, y, p) in image.enumerate_pixels() {
        let (xi, yi) = (x as i64, y as i64);
        let Some(surface) = surface_at(xi, yi) else {
            continue;
        };
        let interior = (-MARGIN..=MARGIN)
            .all(|dy| (-MARGIN..=MARGIN).all(|dx| surface_at(xi + dx, yi + dy) == Some(surface)));
        if !interior {
            continue;
        }
        let change = previous.map_or(0, |previous| {
            let q = previous.get_pixel(x, y);
            (0..3)
                .map(|c| p[c].saturating_sub(q[c]) as u32)
                .max()
                .unwrap_or(0)
        });
        let key = (change, luma(p));
        if best.is_none_or(|(b, ..)| key > b) {
            best = Some((key, x, y));
        }
    }
    let Some((_, x, y)) = best else {
        return Ok(None);
    };
    let step = lab.step.number() as usize;
    let formulas = reference::Formulas::Guarded;
    let mut cache = TextureCache::default();
    let probe = reference::probe(&mut scene, step, formulas, x, y, &mut cache)?;
    let Seen::Surface(shaded) = &probe.seen else {
        return Ok(None);
    };
    let colour_of = |name: &str| match name {
        "fragmentColor" => Some(shaded.colour),
        _ => (shaded.terms.iter()).find_map(|(n, v)| match v {
            Value::Colour(c) if *n == name => Some(*c),
            _ => None,
        }),
    };
    let rows = (reference_lines(&probe).lines())
        .filter_map(|line| line.split_once(" = "))
        .map(|(name, value)| Row {
            name: name.to_string(),
            value: value.to_string(),
            swatch: colour_of(name).map(|c| [c.x, c.y, c.z].map(srgb_code)),
        })
        .collect();
    Ok(Some(OnePixel {
        x,
        y,
        rule: rule(if previous.is_none() { 1 } else { step }),
        rows,
        screen: image.get_pixel(x, y).0,
    }))
}
