//! The panel's Pixel section: the pinned pixel's terms, in the shader's order and by
//! its GLSL names, from the reference, beside what the GPU drew there; then the running
//! shader's own variables there, the GPU's values beside the answer's of the same name.

use egui::{Color32, RichText, Ui};
use glam::DVec3;
use reference::pixel::{Seen, Shaded};
use reference::sampling::srgb_code;
use reference::shading::Value;

use lab_check::exercise::references::MAX_CODES;
use lab_check::probe::yours::{self, Agreement, Yours};
use lab_check::probe::{difference, format_with_raw, seen_name, vector, Difference, PixelProbe};

/// What the window knows of the pinned pixel.
pub struct Shown {
    /// In the 3D view, physical pixels, origin top-left.
    pub pixel: [u32; 2],
    /// The 3D view's size in physical pixels.
    pub size: [u32; 2],
    /// The reference's terms, or why there are none.
    pub reference: Option<Result<PixelProbe, String>>,
    /// The current shader's output there, linear.
    pub gpu: Option<[f32; 4]>,
    /// The 8-bit sRGB code on screen.
    pub screen: Option<[u8; 3]>,
    /// The running shader's own variables there, or why there are none.
    pub yours: Option<Result<Yours, String>>,
    /// Some value is from before the last change (the new one is being computed).
    pub updating: bool,
}

const HINT: &str = "click the 3D view to see one pixel's terms";

/// The section's contents; true when Unpin was clicked.
pub fn pixel(ui: &mut Ui, shown: Option<&Shown>) -> bool {
    let Some(shown) = shown else {
        ui.small(HINT);
        return false;
    };
    let mut unpin = false;
    ui.horizontal(|ui| {
        let [x, y] = shown.pixel;
        let [w, h] = shown.size;
        ui.label(format!("pixel ({x}, {y}) of {w}×{h}"));
        if shown.updating {
            ui.small("updating…");
        }
        unpin = (ui.button("Unpin"))
            .on_hover_text("Forget this pixel (a click on its marker does too)")
            .clicked();
    });
    let probe = match &shown.reference {
        None => {
            ui.small("computing…");
            None
        }
        Some(Err(error)) => {
            ui.colored_label(Color32::LIGHT_RED, format!("error: {error}"));
            None
        }
        Some(Ok(probe)) => Some(probe),
    };
    let seen = probe.map(|p| &p.seen);
    egui::Grid::new("pixel terms")
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            match seen {
                Some(Seen::Nothing) => row(ui, "material", "none: no surface here", None),
                Some(Seen::LightMarker) => row(
                    ui,
                    "material",
                    "the light's marker (its own shader, one colour)",
                    None,
                ),
                Some(Seen::Surface(s)) => surface(ui, s),
                None => {}
            }
            gpu_and_screen(ui, shown, probe);
        });
    your_variables(ui, shown, seen);
    unpin
}

/// The running shader's variables at the pixel beside the answer's of the same name,
/// the first that differs marked.
fn your_variables(ui: &mut Ui, shown: &Shown, seen: Option<&Seen>) {
    let yours = match &shown.yours {
        None => return,
        Some(Err(why)) => {
            ui.small(format!("your shader's variables: {why}"));
            return;
        }
        Some(Ok(yours)) => yours,
    };
    ui.label(
        RichText::new("Your shader's variables (the GPU)")
            .small()
            .strong(),
    )
    .on_hover_text(
        "Each local variable of your main() at this pixel, written out by a copy of \
             your shader, beside the answer's term of the same name",
    );
    if let Some(why) = &yours.none_here {
        ui.small(why);
    }
    let terms = match seen {
        Some(Seen::Surface(s)) => &s.terms[..],
        _ => &[],
    };
    let compared = yours::compare(yours, terms);
    egui::Grid::new("pixel yours")
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            for c in &compared {
                let t = &c.term;
                let name = RichText::new(format!("{} (line {})", t.name, t.line)).small();
                ui.label(name);
                let value = RichText::new(yours::format_read(&t.read))
                    .monospace()
                    .small();
                let words = yours::agreement_words(c);
                let value = match c.agreement {
                    Agreement::Differs | Agreement::Unclamped => value.color(Color32::LIGHT_RED),
                    _ => value,
                };
                let hover = match &c.answer {
                    Some(a) => format!("the answer's: {} {words}", format_with_raw(a)),
                    None => "the answer has no term of this name".into(),
                };
                ui.label(value).on_hover_text(hover);
                match (c.first, yours::colour_of(&t.read)) {
                    (true, _) => {
                        ui.label(
                            RichText::new("← first to differ")
                                .small()
                                .color(Color32::LIGHT_RED),
                        );
                    }
                    (false, Some(colour)) => swatch(ui, encoded(colour)),
                    (false, None) => {
                        ui.label("");
                    }
                }
                ui.end_row();
            }
        });
    ui.small(yours::first_line(&compared));
}

/// The surface's inputs, the shader's terms and its output.
fn surface(ui: &mut Ui, s: &Shaded) {
    row(ui, "material", &s.material, None);
    let n = s.input.view_space_normal;
    let normal = format!("{}, length {:.4}", vector(n), n.length());
    row(ui, "v2f_viewSpaceNormal", &normal, None);
    let p = vector(s.input.view_space_position);
    row(ui, "v2f_viewSpacePosition", &p, None);
    let uv = s.input.tex_coord;
    row(
        ui,
        "v2f_texCoord",
        &format!("({:.4}, {:.4})", uv.x, uv.y),
        None,
    );
    for (name, value) in &s.terms {
        let colour = match value {
            Value::Colour(c) => Some(encoded(*c)),
            _ => None,
        };
        row(ui, name, &format_with_raw(value), colour);
    }
    let c = s.colour;
    let output = format!("({:.4}, {:.4}, {:.4}, {:.4})", c.x, c.y, c.z, s.alpha);
    row(ui, "fragmentColor", &output, Some(encoded(c)));
}

/// The GPU's float value, the screen's code and how far the screen is from the
/// reference (as `--probe` says it: an edge the GPU may draw either way cannot say).
fn gpu_and_screen(ui: &mut Ui, shown: &Shown, probe: Option<&PixelProbe>) {
    match shown.gpu {
        Some(g) => {
            let text = format!("({:.4}, {:.4}, {:.4}, {:.4})", g[0], g[1], g[2], g[3]);
            let colour = DVec3::new(g[0] as f64, g[1] as f64, g[2] as f64);
            row(ui, "gpu", &text, Some(encoded(colour)));
        }
        None => row(ui, "gpu", "…", None),
    }
    let Some([r, g, b]) = shown.screen else {
        return row(ui, "screen", "…", None);
    };
    row(
        ui,
        "screen",
        &format!("({r}, {g}, {b})"),
        Some(Color32::from_rgb(r, g, b)),
    );
    let Some(probe) = probe else {
        return;
    };
    let text = match difference(probe, [r, g, b]) {
        None => return,
        Some(Difference::Blended) => RichText::new("blended, not compared"),
        Some(Difference::Codes(off)) => {
            let text = format!("{off} codes ({MAX_CODES} allowed)");
            match off > MAX_CODES {
                true => RichText::new(format!("{text}: over")).color(Color32::LIGHT_RED),
                false => RichText::new(text),
            }
        }
        Some(Difference::OtherSide(drawn)) => RichText::new(format!(
            "cannot say: on an edge; the GPU drew {drawn} instead of {}, which GL allows",
            seen_name(&probe.seen)
        )),
    };
    ui.label(RichText::new("difference").small());
    ui.label(text.monospace().small());
    ui.end_row();
}

/// One quantity: its GLSL name, its value and, for a colour, a swatch.
fn row(ui: &mut Ui, name: &str, value: &str, swatch: Option<Color32>) {
    ui.label(RichText::new(name).small());
    ui.label(RichText::new(value).monospace().small());
    if let Some(colour) = swatch {
        self::swatch(ui, colour);
    }
    ui.end_row();
}

/// A small square of `colour`.
fn swatch(ui: &mut Ui, colour: Color32) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 14.0), egui::Sense::hover());
    ui.painter().rect_filled(rect, 2.0, colour);
}

/// A linear colour as the screen shows it: sRGB-encoded and clamped.
fn encoded(c: DVec3) -> Color32 {
    Color32::from_rgb(srgb_code(c.x), srgb_code(c.y), srgb_code(c.z))
}
