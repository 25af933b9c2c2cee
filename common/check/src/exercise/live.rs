//! The window's check in exercise mode: `--check` itself, on a thread of its own. After
//! each good save of the exercise file, the thread judges the file as `--check` does
//! ([`super::Scene`]: the step's own scene, its references, the child render), so the
//! panel's verdict is the command line's whatever the window draws. The panel shows
//! match or differs per view, the mean and max differences, the worst view, and can lay
//! that view's heat map over the 3D view.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::Arc;

use egui::{Color32, RichText, Ui};

use super::check::{self, Verdict};
use super::{heatmap, summary, worst_pixel, Outcome, Scene};
use lab_render::step::Step;

/// What the window calls when a check is done, so that it draws the panel again.
pub type Wake = Arc<dyn Fn() + Send + Sync>;

/// A file to check, and when it was saved (the time the panel shows).
struct Request {
    file: PathBuf,
    at: String,
}

/// What the thread hands back for a request: a judgement, or why the check cannot run.
type Answer = Result<Checked, String>;

/// One judgement of the exercise file, as `--check` gives it.
struct Checked {
    /// The verdict, or why the file has no frames (it does not build, it is too slow…).
    outcome: Result<Box<Verdict>, String>,
    /// The worst view's heat map, when a view differs.
    heat_map: Option<image::RgbImage>,
    /// The table `--check` prints.
    table: String,
    /// What the verdict is of: the file, and when it was saved.
    checked: String,
}

pub struct LiveCheck {
    /// The exercise file: the one file the check judges.
    file: PathBuf,
    requests: Sender<Request>,
    answers: Receiver<Answer>,
    /// A check asked for and not answered yet.
    running: bool,
    last: Option<Checked>,
    /// Why the last check could not run, if it could not.
    error: Option<String>,
    show_heat_map: bool,
    heat_map: Option<egui::TextureHandle>,
    /// Why the verdict no longer holds (a broken save, another shader drawn), if it does not.
    out_of_date: Option<String>,
}

impl LiveCheck {
    /// Starts the check's thread and checks `file` (the exercise file) as it is now.
    pub fn new(step: Step, file: &Path, wake: Wake) -> LiveCheck {
        let (requests, incoming) = mpsc::channel();
        let (answer, answers) = mpsc::channel();
        let spawned = std::thread::Builder::new()
            .name("exercise check".into())
            .spawn(move || work(step, &incoming, &answer, &wake));
        let mut live = LiveCheck {
            file: file.to_path_buf(),
            requests,
            answers,
            running: false,
            last: None,
            error: spawned
                .err()
                .map(|e| format!("cannot start the check's thread: {e}")),
            show_heat_map: false,
            heat_map: None,
            out_of_date: None,
        };
        live.recheck();
        live
    }

    /// Checks the exercise file again (after a good save, F5 or "Check again"). Until
    /// the answer comes, the verdict shown is the last one, marked as being checked.
    pub fn recheck(&mut self) {
        let at = lab_scene::clock::LocalTime::now().time_of_day();
        let request = Request {
            file: self.file.clone(),
            at,
        };
        match self.requests.send(request) {
            Ok(()) => self.running = true,
            Err(_) => self.error = Some("the check's thread has stopped".into()),
        }
    }

    /// Takes the thread's answers; the terminal gets a line per check (and its table).
    pub fn poll(&mut self, messages: &mut Vec<String>) {
        while let Ok(answer) = self.answers.try_recv() {
            self.running = false;
            self.heat_map = None;
            match answer {
                Ok(checked) => {
                    messages.push(checked.table.trim_end().to_string());
                    messages.push(format!("check: {}", headline(&checked)));
                    self.last = Some(checked);
                    self.error = None;
                    self.out_of_date = None;
                }
                Err(error) => {
                    messages.push(format!("check: cannot check: {error}"));
                    self.error = Some(error);
                    if self.last.is_some() {
                        self.out_of_date = Some("the last check could not run".into());
                    }
                }
            }
        }
    }

    /// The verdict no longer holds, and why: it stays shown, marked out of date, until
    /// the next check.
    pub fn out_of_date(&mut self, why: String) {
        if self.last.is_some() {
            lab_message(&why);
            self.out_of_date = Some(why);
        }
    }

    /// The check's part of the panel.
    pub fn panel(&mut self, ui: &mut Ui) {
        egui::CollapsingHeader::new("Exercise check")
            .default_open(true)
            .show(ui, |ui| self.contents(ui));
    }

    fn contents(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            let again = ui
                .add_enabled(!self.running, egui::Button::new("Check again"))
                .on_hover_text("Check the exercise file as it is on disk now (F5)");
            if again.clicked() {
                self.recheck();
            }
            if self.running {
                ui.spinner();
                ui.small("checking…");
            }
        });
        if let Some(error) = &self.error {
            ui.colored_label(
                Color32::LIGHT_RED,
                format!("cannot check: {error}. Mend it, then Check again (F5)."),
            );
        }
        let Some(last) = &self.last else {
            return;
        };
        ui.small(format!("checked: {}", last.checked));
        if let Some(why) = &self.out_of_date {
            ui.colored_label(
                Color32::YELLOW,
                format!("OUT OF DATE: {why}. The verdict below was for the last good save."),
            );
        }
        // An out-of-date verdict is shown dimmed, not in the colours of a current one.
        let stale = self.out_of_date.is_some() || self.running;
        if stale {
            ui.multiply_opacity(0.5);
        }
        let verdict = match &last.outcome {
            Ok(verdict) => verdict,
            Err(failure) => {
                ui.colored_label(Color32::LIGHT_RED, format!("FAIL: {failure}"));
                return;
            }
        };
        views_grid(ui, verdict);
        let colour = if verdict.pass {
            Color32::LIGHT_GREEN
        } else {
            Color32::LIGHT_RED
        };
        ui.label(RichText::new(summary(verdict).trim_end()).color(colour));
        ui.small(format!("codes of 255; {}", super::tolerance()));
        if !verdict.pass && !stale && last.heat_map.is_some() {
            ui.checkbox(&mut self.show_heat_map, "Show the worst view's heat map")
                .on_hover_text(heatmap::scale());
        }
        if let Some(worst) = &verdict.worst_pixel {
            worst_pixel(ui, worst, verdict);
        }
    }

    /// Over the 3D view when the toggle is on: the worst view's heat map.
    /// Not over a pass (all black: it would show nothing) or an out-of-date verdict.
    pub fn overlay(&mut self, root: &mut Ui) {
        if !self.show_heat_map || self.out_of_date.is_some() || self.running {
            return;
        }
        let Some(last) = &self.last else {
            return;
        };
        let (Ok(verdict), Some(map)) = (&last.outcome, &last.heat_map) else {
            return;
        };
        let Some(worst) = verdict.worst().filter(|_| !verdict.pass) else {
            return;
        };
        let texture = self.heat_map.get_or_insert_with(|| {
            let size = [map.width() as usize, map.height() as usize];
            let image = egui::ColorImage::from_rgb(size, map.as_raw());
            root.ctx()
                .load_texture("exercise heat map", image, egui::TextureOptions::NEAREST)
        });
        let name = verdict.views[worst].name.clone();
        egui::CentralPanel::no_frame().show(root, |ui| {
            let size = ui.available_size();
            let aspect = check::CHECK_SIZE[0] as f32 / check::CHECK_SIZE[1] as f32;
            let fitted = egui::vec2(
                size.x.min(size.y * aspect),
                size.x.min(size.y * aspect) / aspect,
            );
            ui.vertical_centered(|ui| {
                ui.label(RichText::new(format!("heat map: {name}")).color(Color32::WHITE));
                ui.image((texture.id(), fitted));
                legend(ui);
            });
        });
    }
}

/// The check's thread: builds `--check`'s scene for `step` once (again after a failure,
/// at the next request), then judges each requested file, the latest when several wait.
fn work(step: Step, requests: &Receiver<Request>, answers: &Sender<Answer>, wake: &Wake) {
    let mut scene: Option<Scene> = None;
    while let Ok(mut request) = requests.recv() {
        while let Ok(newer) = requests.try_recv() {
            request = newer;
        }
        if scene.is_none() {
            match Scene::new(step.clone()) {
                Ok(made) => scene = Some(made),
                Err(error) => {
                    let _ = answers.send(Err(format!("{error:#}")));
                    wake();
                    continue;
                }
            }
        }
        let Some(scene) = &mut scene else { continue };
        let judged = scene.judge(&request.file);
        let name = request.file.file_name().unwrap_or_default();
        let checked = format!("{} as saved at {}", name.to_string_lossy(), request.at);
        let (outcome, heat_map) = match judged.outcome {
            Outcome::Checked(verdict, frames) => {
                let worst = verdict.worst().filter(|_| !verdict.pass);
                let map = worst.and_then(|w| Some(scene.references.heat_map(w, frames.get(w)?)));
                (Ok(verdict), map)
            }
            Outcome::Failed(failure) => (Err(failure.to_string()), None),
        };
        let answer = Checked {
            outcome,
            heat_map,
            table: judged.text,
            checked,
        };
        if answers.send(Ok(answer)).is_err() {
            return;
        }
        wake();
    }
}

/// The check in one line, for the terminal.
fn headline(checked: &Checked) -> String {
    let verdict = match &checked.outcome {
        Ok(verdict) => verdict,
        Err(failure) => return format!("FAIL: {}", failure.replace('\n', " ")),
    };
    let mut words = summary(verdict).trim_end().replace('\n', " ");
    if let Some(worst) = &verdict.worst_pixel {
        let view = verdict.views.get(worst.view).map_or("", |v| &v.name);
        words = format!("{words} {}", worst_pixel::headline(worst, view));
    }
    words
}

/// A row per view: match or differs, the mean and the max.
fn views_grid(ui: &mut Ui, verdict: &Verdict) {
    let worst = verdict.worst();
    egui::Grid::new("exercise views")
        .striped(true)
        .show(ui, |ui| {
            ui.strong("view");
            ui.strong("");
            ui.strong("mean");
            ui.strong("max");
            ui.end_row();
            for (i, view) in verdict.views.iter().enumerate() {
                let d = view.difference;
                let name = if Some(i) == worst && !view.passes() {
                    format!("{} (worst)", view.name)
                } else {
                    view.name.clone()
                };
                ui.small(name);
                if view.passes() {
                    ui.colored_label(Color32::LIGHT_GREEN, "match");
                } else {
                    ui.colored_label(Color32::LIGHT_RED, "differs");
                }
                ui.small(format!("{:.3}", d.mean));
                ui.small(d.max.to_string());
                ui.end_row();
            }
        });
}

/// The worst pixel in a line, and a few of the answer's terms there; all of them on hover.
fn worst_pixel(ui: &mut Ui, worst: &super::verdict::WorstPixel, verdict: &Verdict) {
    let view = verdict.views.get(worst.view).map_or("", |v| &v.name);
    let all = worst_pixel::hover_text(worst);
    ui.label(worst_pixel::headline(worst, view))
        .on_hover_text(&all);
    let key = worst_pixel::key_lines(worst);
    if !key.is_empty() {
        ui.small(format!("the answer there: {}", key.join("; ")))
            .on_hover_text(all);
    }
}

/// The heat map's colour scale: black (no change) → red → yellow → white, with codes.
fn legend(ui: &mut Ui) {
    let (width, height) = (240.0, 12.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, height), egui::Sense::hover());
    let full = heatmap::FULL_SCALE_CODES as f32;
    let steps = 48;
    for i in 0..steps {
        let codes = full * (i as f32 + 0.5) / steps as f32;
        let t = ((codes * heatmap::GAIN as f32).min(255.0) * 3.0) as u32;
        let ramp = |start: u32| t.saturating_sub(start).min(255) as u8;
        let x0 = rect.left() + width * i as f32 / steps as f32;
        let cell = egui::Rect::from_min_max(
            egui::pos2(x0, rect.top()),
            egui::pos2(x0 + width / steps as f32 + 0.5, rect.bottom()),
        );
        let colour = Color32::from_rgb(ramp(0), ramp(255), ramp(510));
        ui.painter().rect_filled(cell, 0.0, colour);
    }
    ui.label(
        RichText::new(format!(
            "0 (same)   {:.0}   {:.0}   {} or more codes of 255",
            full / 3.0,
            full * 2.0 / 3.0,
            heatmap::FULL_SCALE_CODES
        ))
        .color(Color32::WHITE)
        .small(),
    );
}

fn lab_message(why: &str) {
    eprintln!("check: out of date: {why}");
}
