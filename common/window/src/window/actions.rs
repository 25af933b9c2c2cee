//! What the panel asks the window to do with GL (a model, a shader, a cube map, a
//! figure, a file to write), the screenshot the panel's button and F12 take, a rebuilt
//! shader, and quitting.

use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result};

use super::{register_thumbnails, Running};
use crate::ui::{self, Action, History, LocalTime, Pick, Replay, SAVED_FOLDER};
use lab_render::headless::render_srgb;
use lab_render::reload::Reload;
use lab_scene::files;
use lab_scene::settings::Settings;
use lab_scene::settings_file;
use winit::dpi::PhysicalPosition;
use winit::event::MouseButton;
use winit::event_loop::ActiveEventLoop;

/// The student's own settings, kept while a figure is shown, and their edits' history.
pub(super) struct Own {
    settings: Settings,
    shader: PathBuf,
    history: History,
}

impl Running {
    /// Esc or the window's close button: quits, or with panel edits not saved asks first.
    pub(super) fn quit_asked(&mut self, event_loop: &ActiveEventLoop) {
        if self.ui.history.unsaved() {
            self.ui.asking_to_quit = true;
        } else {
            event_loop.exit();
        }
    }

    /// A shader built or failed: the panel's status under the shader's name, and the
    /// exercise check, which judges a good build and is out of date after a bad one.
    pub(super) fn reloaded(&mut self, outcome: &Reload) {
        self.marks.reload(outcome);
        self.pixel.program_changed();
        match outcome {
            Reload::Loaded(_) => {
                self.ui.shader_status.loaded();
                self.check_exercise_file(true);
            }
            Reload::Failed(_) => {
                self.ui.shader_status.failed();
                if let Some(live) = &mut self.exercise {
                    let file = self.lab.fragment_shader().file_name().unwrap_or_default();
                    live.out_of_date(format!(
                        "the last save of {} does not build",
                        file.to_string_lossy()
                    ));
                }
            }
        }
    }

    /// Carries out what the panel asked for; a failure is shown and the old state kept.
    pub(super) fn act(&mut self, action: Action) {
        // What was written, and where, is worth a line in the terminal too.
        let writes = matches!(
            action,
            Action::SaveSettings(_) | Action::Screenshot | Action::Quit { save: Some(_) }
        );
        // A new shader, cube map or figure changes the GPU's value at the pinned pixel.
        self.pixel.program_changed();
        let result = match action {
            Action::Pick(pick) => self.load_pick(pick, None),
            Action::Replay(replay) => self.load_pick(replay.pick.clone(), Some(replay)),
            Action::SaveSettings(path) => self.save_settings(&path),
            Action::Screenshot => self.screenshot(),
            Action::Unpin => {
                self.pixel.unpin();
                Ok("unpinned the pixel".into())
            }
            Action::Quit { save } => {
                let saved = save.map(|path| self.save_settings(&path)).transpose();
                if saved.is_ok() {
                    self.quit = true;
                }
                self.ui.asking_to_quit = false;
                saved.map(Option::unwrap_or_default)
            }
        };
        self.ui.status = match result {
            Ok(done) => {
                // A full or closed stdout must not close the window (and lose edits).
                if writes {
                    if let Err(error) = files::print(format_args!("{done}\n")) {
                        eprintln!("warning: {error:#}");
                    }
                }
                done
            }
            Err(error) => {
                eprintln!("error: {error:#}");
                format!("error: {error:#}")
            }
        };
    }

    /// Loads a pick from the panel, an edit in its history; or, with `replay`, an undone
    /// or redone one, filed back once loaded. A pick that fails is no edit.
    fn load_pick(&mut self, pick: Pick, replay: Option<Replay>) -> Result<String> {
        let gl = &self.gl;
        let before = self.picked_now(&pick);
        let done = match &pick {
            Pick::Model(path) => self.load_model(path),
            Pick::Shader(path) => Ok(self.switch_shader(path)),
            Pick::Environment(name) => {
                (self.lab.set_environment(gl, name)).map(|()| format!("environment {name}"))
            }
            Pick::Figure(name) => {
                let figure = (name.as_ref()).map(|name| {
                    let found = self.ui.figures.iter().find(|f| &f.name == name);
                    found
                        .cloned()
                        .with_context(|| format!("no figure {name} in this step"))
                });
                figure
                    .transpose()
                    .and_then(|figure| self.show_figure(figure))
            }
        }?;
        match replay {
            Some(replay) => self.ui.history.replayed(replay),
            // "none" brings back the student's own settings and their own edits, the
            // last first: it undoes the visit to the figures rather than adding to it.
            None if pick == Pick::Figure(None) => {}
            None => {
                let after = self.picked_now(&pick);
                self.ui.history.picked(before, after);
            }
        }
        Ok(done)
    }

    /// What is loaded now of the kind of `pick`.
    fn picked_now(&self, pick: &Pick) -> Pick {
        match pick {
            Pick::Model(_) => Pick::Model(self.lab.model.data.path.clone()),
            Pick::Shader(_) => Pick::Shader(self.lab.fragment_shader().to_path_buf()),
            Pick::Environment(_) => Pick::Environment(self.lab.settings.environment.clone()),
            Pick::Figure(_) => Pick::Figure(self.lab.figure.clone()),
        }
    }

    fn load_model(&mut self, path: &Path) -> Result<String> {
        self.lab.set_model(&self.gl, path)?;
        self.pixel.model_changed();
        register_thumbnails(&mut self.egui, &mut self.ui, &self.lab);
        self.ui.selected_material = ui::first_material(&self.lab);
        self.ui.model_to_open = None;
        let path = path.canonicalize().unwrap_or(path.to_path_buf());
        if !self.ui.models.contains(&path) {
            self.ui.models.push(path.clone());
        }
        Ok(format!("loaded {}", path.display()))
    }

    /// A button let go after it was pressed over the 3D view: with the left one near
    /// where it went down, a click, not a drag.
    pub(super) fn released(&mut self, button: MouseButton) {
        let (at, now) = (self.pressed_at.take(), self.cursor);
        let slop = super::pinned::CLICK_SLOP * self.window.scale_factor();
        let near = |at: PhysicalPosition<f64>| {
            (at.x - now.x).abs() <= slop && (at.y - now.y).abs() <= slop
        };
        if button == MouseButton::Left && at.is_some_and(near) {
            self.clicked_view();
        }
    }

    /// A click (no drag) on the 3D view at the cursor: pins that pixel, or on the
    /// pinned one's marker unpins it.
    fn clicked_view(&mut self) {
        let x = (self.cursor.x - self.panel_pixels() as f64).floor();
        let y = self.cursor.y.floor();
        let [width, height] = self.lab.settings.size;
        if x < 0.0 || y < 0.0 || x >= width as f64 || y >= height as f64 {
            return;
        }
        let [x, y] = [x as u32, y as u32];
        let slop = super::pinned::CLICK_SLOP * self.window.scale_factor();
        let on_marker = (self.pixel.pinned())
            .is_some_and(|[px, py]| x.abs_diff(px) as f64 <= slop && y.abs_diff(py) as f64 <= slop);
        self.ui.status = if on_marker {
            self.pixel.unpin();
            "unpinned the pixel".into()
        } else {
            self.pixel.pin([x, y]);
            format!("pinned pixel ({x}, {y}): its terms are in Pixel, at the panel's foot")
        };
    }

    /// The Fragment Shader combo. The exercise check belongs to the file it checked: it
    /// is out of date while another file draws, and checked again on coming back.
    fn switch_shader(&mut self, path: &Path) -> String {
        let outcome = self.lab.set_fragment_shader(&self.gl, path);
        match &outcome {
            Some(Reload::Failed(_)) => self.ui.shader_status.failed(),
            Some(Reload::Loaded(_)) => self.ui.shader_status.loaded(),
            None => {}
        }
        self.check_exercise_file(matches!(outcome, Some(Reload::Loaded(_))));
        format!("fragment shader {}", path.display())
    }

    /// After the window's shader changed: the exercise check belongs to the exercise
    /// file, so it is checked again when that file is back (and `built`), and is out of
    /// date while another file draws.
    pub(super) fn check_exercise_file(&mut self, built: bool) {
        let Some(live) = &mut self.exercise else {
            return;
        };
        let same = |a: &Path, b: &Path| a.canonicalize().ok() == b.canonicalize().ok();
        let drawn = self.lab.fragment_shader().to_path_buf();
        if same(&drawn, &self.start_shader) {
            if built {
                live.recheck();
            }
        } else {
            live.out_of_date(format!(
                "the window now draws {}, not your {}; pick it again in Fragment Shader to \
                 check it",
                ui::short_name(&drawn),
                ui::short_name(&self.start_shader)
            ));
        }
    }

    /// A figure over the step's defaults; `None` puts back the student's own settings, as
    /// they were when the first figure was picked.
    fn show_figure(&mut self, figure: Option<lab_render::figures::Figure>) -> Result<String> {
        let gl = &self.gl;
        let name = figure.as_ref().map(|f| f.name.clone());
        let own = self.own.is_none().then(|| Own {
            settings: self.lab.settings.clone(),
            shader: self.lab.fragment_shader().to_path_buf(),
            history: self.ui.history.clone(),
        });
        self.lab.set_figure(gl, figure.as_ref())?;
        if figure.is_some() {
            // The edits made on the student's own settings wait in `own`; from one figure
            // to another they stay, so that Undo goes back through the figures.
            if self.own.is_none() {
                self.ui.history.forget_edits();
            }
            self.own = self.own.take().or(own);
        } else if let Some(own) = self.own.take() {
            let size = self.lab.settings.size;
            if own.settings.environment != self.lab.settings.environment {
                self.lab.set_environment(gl, &own.settings.environment)?;
            }
            if own.shader != self.lab.fragment_shader() {
                self.lab.set_fragment_shader(gl, &own.shader);
            }
            self.lab.settings = Settings {
                size,
                ..own.settings
            };
            self.ui.history.restore(own.history);
        }
        let shader = self.lab.fragment_shader().to_path_buf();
        if !self.ui.fragment_shaders.contains(&shader) {
            self.ui.fragment_shaders.push(shader);
        }
        self.check_exercise_file(self.lab.reloader.error.is_none());
        Ok(name.map_or("your own settings".into(), |n| format!("figure {n}")))
    }

    fn save_settings(&mut self, path: &Path) -> Result<String> {
        if let Some(folder) = path.parent().filter(|f| !f.as_os_str().is_empty()) {
            std::fs::create_dir_all(folder)
                .with_context(|| format!("cannot create {}", folder.display()))?;
        }
        settings_file::save(&self.lab.settings, path)?;
        self.ui.history.saved();
        Ok(format!("saved {}", full_path(path).display()))
    }

    /// Renders the 3D view offscreen, as `--screenshot` does, and writes the PNG with the
    /// settings beside it, so `--screenshot --settings` remakes it exactly.
    fn screenshot(&mut self) -> Result<String> {
        let gl = &self.gl;
        let folder = PathBuf::from(SAVED_FOLDER);
        std::fs::create_dir_all(&folder)
            .with_context(|| format!("cannot create {}", full_path(&folder).display()))?;
        let stem = format!(
            "{}-{}",
            self.lab.step.name,
            LocalTime::now().for_file_name()
        );
        // Two in one second get -2, -3: a screenshot never replaces another.
        let png = (1..)
            .map(|n| match n {
                1 => folder.join(format!("{stem}.png")),
                n => folder.join(format!("{stem}-{n}.png")),
            })
            .find(|p| !p.exists() && !p.with_extension("toml").exists())
            .unwrap_or_default();
        let [width, height] = self.lab.settings.size;
        self.lab.finish_loading(gl)?;
        let image = render_srgb(gl, &mut self.lab, width, height)?;
        files::save_image(&image, &png)?;
        settings_file::save(&self.lab.settings, &png.with_extension("toml"))?;
        let scale = self.window.scale_factor();
        Ok(format!(
            "wrote {} ({width}x{height} pixels, the 3D view at scale factor {scale}) and its .toml",
            full_path(&png).display()
        ))
    }
}

/// `path` from the root, for messages that say where a file went.
fn full_path(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}
