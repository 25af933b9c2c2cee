//! What the panel asks the window to do with GL (a model, a shader, a cube map, a
//! figure, a file to write), and the screenshot the panel's button and F12 take.

use std::path::PathBuf;
use std::time::{SystemTime, UNIX_EPOCH};

use anyhow::{Context as _, Result};

use super::{register_thumbnails, Running};
use crate::files;
use crate::headless::render_srgb;
use crate::settings_file;
use crate::ui::{self, Action};

impl Running {
    /// Carries out what the panel asked for; a failure is shown and the old state kept.
    pub(super) fn act(&mut self, action: Action) {
        let gl = &*self.gl;
        // What was written, and where, is worth a line in the terminal too.
        let writes = matches!(action, Action::SaveSettings(_) | Action::Screenshot);
        let result = match action {
            Action::LoadModel(path) => self.lab.set_model(gl, &path).map(|()| {
                register_thumbnails(&mut self.egui, &mut self.ui, &self.lab);
                self.ui.selected_material = ui::first_material(&self.lab);
                format!("loaded {}", path.display())
            }),
            Action::LoadFragmentShader(path) => {
                self.lab.set_fragment_shader(gl, &path);
                Ok(format!("fragment shader {}", path.display()))
            }
            Action::LoadEnvironment(name) => self
                .lab
                .set_environment(gl, &name)
                .map(|()| format!("environment {name}")),
            Action::SaveSettings(path) => settings_file::save(&self.lab.settings, &path)
                .map(|()| format!("saved {}", path.display())),
            Action::Screenshot => self.screenshot(),
            Action::ShowFigure(figure) => {
                let name = figure.as_ref().map(|f| f.name.clone());
                self.lab.set_figure(gl, figure.as_ref()).map(|()| {
                    let shader = self.lab.fragment_shader().to_path_buf();
                    if !self.ui.fragment_shaders.contains(&shader) {
                        self.ui.fragment_shaders.push(shader);
                    }
                    name.map_or("the step's default view".into(), |n| format!("figure {n}"))
                })
            }
        };
        self.ui.status = match result {
            Ok(done) => {
                if writes {
                    println!("{done}");
                }
                done
            }
            Err(error) => {
                eprintln!("error: {error:#}");
                format!("error: {error:#}")
            }
        };
    }

    /// Renders the 3D view offscreen, as `--screenshot` does, and writes the PNG with the
    /// settings beside it, so `--screenshot --settings` remakes it exactly.
    fn screenshot(&mut self) -> Result<String> {
        let gl = &*self.gl;
        let folder = PathBuf::from("screenshots");
        std::fs::create_dir_all(&folder)
            .with_context(|| format!("cannot create {}", folder.display()))?;
        let seconds = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map(|d| d.as_secs())
            .unwrap_or(0);
        let png = folder.join(format!("{}-{seconds}.png", self.lab.step.name));
        let [width, height] = self.lab.settings.size;
        let image = render_srgb(gl, &mut self.lab, width, height)?;
        files::save_image(&image, &png)?;
        settings_file::save(&self.lab.settings, &png.with_extension("toml"))?;
        let scale = self.window.scale_factor();
        Ok(format!(
            "wrote {} ({width}x{height} pixels, the 3D view at scale factor {scale}) and its .toml",
            png.display()
        ))
    }
}
