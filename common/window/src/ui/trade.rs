//! The panel's Trade section: the speed–accuracy trades of the running step, each a
//! combo of its variants (the lab's marked), the frame's cost with the picks beside the
//! lab's variants', and its error against the f64 reference for the view on screen.
//! Closed (as it starts, unless `--trade` was given), it costs nothing.

use egui::{Color32, RichText, Ui};

use lab_check::trade::live::{Key, Live, Medians};
use lab_check::trade::ImageError;
use lab_render::lab::Lab;
use lab_scene::trade::{Selection, Trade, TRADES};

/// The section; its contents run only while it is open.
pub fn section(ui: &mut Ui, lab: &mut Lab, live: &mut Live) {
    egui::CollapsingHeader::new("Trade")
        .default_open(lab_scene::trade::given_on_command_line())
        .show(ui, |ui| contents(ui, lab, live));
}

fn contents(ui: &mut Ui, lab: &mut Lab, live: &mut Live) {
    live.opened(ui.ctx());
    let key = Key::of(lab);
    live.poll(&key);
    ui.small("Speed against accuracy: pick a variant; your shader file is not changed.");
    let step = lab.step.number() as usize;
    let mut selection = lab.trade.selection.clone();
    egui::Grid::new("trades").num_columns(2).show(ui, |ui| {
        for info in TRADES.iter().filter(|t| t.applies_to(step)) {
            // The title without its command-line hint, which the hover gives.
            let title = info.title.split(" (").next().unwrap_or(info.title);
            ui.label(title)
                .on_hover_text(format!("{}: --trade {}=…", info.title, info.name));
            variant_combo(ui, info.trade, &mut selection);
            ui.end_row();
        }
    });
    if selection != lab.trade.selection {
        lab.trade.set(selection);
    }
    if let Some(error) = &lab.trade.error {
        ui.colored_label(Color32::LIGHT_RED, error);
    }
    ui.separator();
    cost(ui, lab, live);
    ui.separator();
    error(ui, live, &key);
}

/// The lab's variant is marked; one this lab cannot draw is shown disabled, with why.
fn variant_combo(ui: &mut Ui, trade: Trade, selection: &mut Selection) {
    let info = trade.info();
    let label = |name: &str| {
        if name == info.lab {
            format!("{name} (the lab's)")
        } else {
            name.to_string()
        }
    };
    let current = selection.get(trade);
    egui::ComboBox::from_id_salt(("trade", info.name))
        .selected_text(label(current))
        .width(130.0)
        .show_ui(ui, |ui| {
            for variant in info.variants {
                let why = window_cannot_draw(trade, variant.name).or(variant.built.err());
                let item = egui::Button::selectable(variant.name == current, label(variant.name));
                let response = ui.add_enabled(why.is_none(), item);
                let response = match why {
                    Some(why) => response.on_disabled_hover_text(why),
                    None => response.on_hover_text(variant.about),
                };
                if response.clicked() {
                    selection.set(trade, variant.name);
                }
            }
        });
}

/// What the window itself cannot draw yet, though the command line can.
fn window_cannot_draw(trade: Trade, variant: &str) -> Option<&'static str> {
    (trade == Trade::Msaa && variant != "1")
        .then_some("the window does not draw MSAA yet: --stats --trade msaa=N measures it headless")
}

fn cost(ui: &mut Ui, lab: &Lab, live: &Live) {
    let (now, labs) = live.costs(lab.settings.size);
    ui.label(RichText::new("Cost of the 3D view, median of the last second").strong());
    let gpu_unknown = if live.no_timer_queries() {
        "unknown (no timer queries)"
    } else {
        "measuring…"
    };
    let ms = |v: Option<(f64, usize)>, unknown: &str| {
        v.map_or(unknown.to_string(), |(ms, n)| {
            format!("{ms:.2} ms ({n} frames)")
        })
    };
    egui::Grid::new("trade cost").num_columns(3).show(ui, |ui| {
        ui.small("");
        ui.small("these variants");
        ui.small(if lab.trade.selection.is_lab() {
            ""
        } else {
            "against the lab's"
        });
        ui.end_row();
        for (name, value, lab_value, unknown) in [
            ("GPU", now.gpu, labs.and_then(|l| l.gpu), gpu_unknown),
            ("CPU", now.cpu, labs.and_then(|l| l.cpu), "measuring…"),
        ] {
            ui.small(name);
            ui.small(ms(value, unknown));
            ui.small(if lab.trade.selection.is_lab() {
                String::new()
            } else {
                against(value, lab_value)
            });
            ui.end_row();
        }
    });
    if !lab.trade.selection.is_lab() && labs.is_none_or(|l| l == Medians::default()) {
        ui.small("the lab's variants are not timed at this size yet: pick them for a moment");
    }
}

/// One number of an error, as the grid shows it.
type Column = fn(&ImageError) -> String;

/// `+0.12 ms (+8%)` against the lab's variants.
fn against(value: Option<(f64, usize)>, lab: Option<(f64, usize)>) -> String {
    match (value, lab) {
        (Some((v, _)), Some((l, _))) if l > 0.0 => {
            format!("{:+.2} ms ({:+.0}%)", v - l, 100.0 * (v - l) / l)
        }
        (Some((v, _)), Some(_)) => format!("{v:+.2} ms"),
        _ => String::new(),
    }
}

fn error(ui: &mut Ui, live: &Live, key: &Key) {
    let [width, height] = key.size();
    ui.label(
        RichText::new(format!(
            "Error against the f64 reference, this view ({width}×{height}), in codes"
        ))
        .strong(),
    );
    let shown = live.error(key);
    let measured = match shown.result {
        None => {
            ui.small("measuring… (once the view stops moving)");
            return;
        }
        Some(Err(e)) => {
            ui.colored_label(Color32::LIGHT_RED, format!("error: {e}"));
            return;
        }
        Some(Ok(measured)) => measured,
    };
    let faint = |text: String| {
        let text = RichText::new(text).small();
        if shown.stale {
            text.weak()
        } else {
            text
        }
    };
    let picked = shown.selection.is_some_and(|s| !s.is_lab());
    egui::Grid::new("trade error")
        .num_columns(3)
        .show(ui, |ui| {
            ui.small("");
            ui.small("these variants");
            ui.small(if picked { "the lab's" } else { "" });
            ui.end_row();
            let rows: [(&str, Column); 4] = [
                ("mean", |e| format!("{:.2}", e.mean)),
                ("p99", |e| format!("{:.2}", e.p99)),
                ("max", |e| format!("{:.2}", e.max)),
                ("PSNR", |e| {
                    if e.psnr.is_finite() {
                        format!("{:.1} dB", e.psnr)
                    } else {
                        "infinite".into()
                    }
                }),
            ];
            for (name, value) in rows {
                ui.small(name);
                ui.label(faint(value(&measured.error)));
                ui.label(faint(measured.lab.as_ref().map_or(String::new(), value)));
                ui.end_row();
            }
        });
    if shown.stale {
        ui.small("stale: the view or the variants changed; measuring again…");
    } else if let Some(selection) = shown.selection {
        ui.small(format!("{} pixels, {selection}", measured.error.pixels));
    }
}
