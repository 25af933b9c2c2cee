//! The window's keys and mouse wheel (listed in `cli::CONTROLS`); the window's event
//! handler calls these only for input the panel does not want.

use winit::event::{KeyEvent, MouseScrollDelta};
use winit::keyboard::{Key, NamedKey};

use super::Running;
use crate::ui::Action;

impl Running {
    /// A key pressed while no text field has the focus (see `cli::CONTROLS`); true to quit.
    /// Esc closes an open pop-up (a colour picker, a combo's list) first: egui sees the
    /// same key, and the window quits only on an Esc with nothing open.
    pub(super) fn key(&mut self, event: &KeyEvent) -> bool {
        match event.logical_key.as_ref() {
            Key::Named(NamedKey::Escape) => {
                let open = egui::Popup::is_any_open(&self.egui.egui_ctx) || self.ui.asking_to_quit;
                return !open && !event.repeat;
            }
            _ if event.repeat => {}
            Key::Named(NamedKey::F5) => match self.lab.reload_shaders(&self.gl) {
                Some(outcome) => self.reloaded(&outcome),
                // Nothing to build again: in an exercise, F5 still checks the file again.
                None => self.check_exercise_file(true),
            },
            Key::Named(NamedKey::F12) => self.act(Action::Screenshot),
            Key::Named(NamedKey::Space) => self.toggle_light_animation(),
            Key::Character("r" | "R") => self.lab.settings.camera = self.start_camera.clone(),
            _ => {}
        }
        false
    }

    /// Stops the light's animation, keeping its speeds, or starts it again with them.
    /// A light that never moved starts turning around the model.
    fn toggle_light_animation(&mut self) {
        const FIRST_YAW_SPEED: f32 = 30.0;
        let light = &mut self.lab.settings.light;
        let speeds = (light.yaw_speed, light.pitch_speed);
        if speeds != (0.0, 0.0) {
            self.paused_light = Some(speeds);
            (light.yaw_speed, light.pitch_speed) = (0.0, 0.0);
        } else {
            (light.yaw_speed, light.pitch_speed) =
                self.paused_light.take().unwrap_or((FIRST_YAW_SPEED, 0.0));
        }
    }

    /// The wheel over the 3D view: one notch as 20 px of right-drag; wheel up (away from
    /// the user) moves nearer.
    pub(super) fn wheel(&mut self, delta: MouseScrollDelta) {
        let notches = match delta {
            MouseScrollDelta::LineDelta(_, y) => y,
            MouseScrollDelta::PixelDelta(pixels) => pixels.y as f32 / 20.0,
        };
        self.lab.settings.zoom_camera(-20.0 * notches);
    }
}
