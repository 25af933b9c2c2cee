//! Undo and redo of the panel's edits (Ctrl+Z, Ctrl+Shift+Z). An edit is what the panel
//! changed in one gesture: a drag, a typed value, a click. Undoing it puts back only the
//! values it changed, so the camera a student orbited since, or a light that turns, stay
//! where they are. A pick (a model, a shader, a cube map, a figure) is an edit too: the
//! window loads it, and undoing it loads the one before ([`Replay`]).

use std::path::PathBuf;

use lab_scene::settings::{CameraSettings, LightSettings, MaterialSettings, Settings};

/// A choice in one of the panel's combos.
#[derive(Clone, Debug, PartialEq)]
pub enum Pick {
    Model(PathBuf),
    Shader(PathBuf),
    /// A bundled cube map's name or a folder.
    Environment(String),
    /// A figure by its name, or `None` for the student's own settings.
    Figure(Option<String>),
}

/// An undone (or redone) pick: the window loads `pick`, then files the edit back with
/// [`History::replayed`], so that Redo (or Undo) can take it again.
pub struct Replay {
    pub pick: Pick,
    edit: Edit,
    undone: bool,
}

/// How many edits are kept.
const DEPTH: usize = 200;

#[derive(Clone, Default)]
pub struct History {
    undo: Vec<Edit>,
    redo: Vec<Edit>,
    /// A drag or a text field still in use: its changes join the last edit.
    in_gesture: bool,
    /// Edits made since the settings were last saved (or since the start).
    unsaved: bool,
}

#[derive(Clone)]
enum Edit {
    Values {
        before: Box<Settings>,
        after: Box<Settings>,
    },
    Pick {
        before: Pick,
        after: Pick,
    },
}

impl History {
    /// Notes what the panel changed this frame; `still_editing` when the pointer is down
    /// or a text field has the keyboard, so that the next frame's change is the same edit.
    pub fn track(&mut self, before: &Settings, after: &Settings, still_editing: bool) {
        if before == after {
            self.in_gesture &= still_editing;
            return;
        }
        match self.undo.last_mut() {
            Some(Edit::Values { after: last, .. }) if self.in_gesture => **last = after.clone(),
            _ => self.push(Edit::Values {
                before: Box::new(before.clone()),
                after: Box::new(after.clone()),
            }),
        }
        self.in_gesture = still_editing;
    }

    /// A pick the window has just loaded, `before` being what was loaded until then.
    pub fn picked(&mut self, before: Pick, after: Pick) {
        if before != after {
            self.push(Edit::Pick { before, after });
            self.in_gesture = false;
        }
    }

    fn push(&mut self, edit: Edit) {
        self.undo.push(edit);
        if self.undo.len() > DEPTH {
            self.undo.remove(0);
        }
        self.redo.clear();
        self.unsaved = true;
    }

    /// Undoes the last edit in `settings`, or for a pick returns what the window must
    /// load again.
    pub fn undo(&mut self, settings: &mut Settings) -> Option<Replay> {
        let edit = self.undo.pop()?;
        self.in_gesture = false;
        self.unsaved = true;
        match edit {
            Edit::Values { before, after } => {
                carry_settings(settings, &after, &before);
                self.redo.push(Edit::Values { before, after });
                None
            }
            Edit::Pick { ref before, .. } => Some(Replay {
                pick: before.clone(),
                edit,
                undone: true,
            }),
        }
    }

    /// Makes the last undone edit again, as [`History::undo`] undoes it.
    pub fn redo(&mut self, settings: &mut Settings) -> Option<Replay> {
        let edit = self.redo.pop()?;
        self.in_gesture = false;
        self.unsaved = true;
        match edit {
            Edit::Values { before, after } => {
                carry_settings(settings, &before, &after);
                self.undo.push(Edit::Values { before, after });
                None
            }
            Edit::Pick { ref after, .. } => Some(Replay {
                pick: after.clone(),
                edit,
                undone: false,
            }),
        }
    }

    /// A replayed pick is loaded: Redo (or Undo) takes it next.
    pub fn replayed(&mut self, replay: Replay) {
        match replay.undone {
            true => self.redo.push(replay.edit),
            false => self.undo.push(replay.edit),
        }
        self.unsaved = true;
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Whether the panel changed something since the last save.
    pub fn unsaved(&self) -> bool {
        self.unsaved
    }

    pub fn saved(&mut self) {
        self.unsaved = false;
    }

    /// Forgets the edits (their settings are gone: another model, a figure), but not
    /// that some were not saved.
    pub fn forget_edits(&mut self) {
        *self = History {
            unsaved: self.unsaved,
            ..History::default()
        };
    }

    /// Takes `other`'s edits back (the student's own, after a figure), unsaved if
    /// either's were.
    pub fn restore(&mut self, other: History) {
        let unsaved = self.unsaved || other.unsaved;
        *self = History { unsaved, ..other };
    }
}

/// Sets in `current` each value that differs between `from` and `to` to `to`'s.
fn carry<T: PartialEq + Clone>(current: &mut T, from: &T, to: &T) {
    if from != to {
        *current = to.clone();
    }
}

fn carry_settings(current: &mut Settings, from: &Settings, to: &Settings) {
    carry_camera(&mut current.camera, &from.camera, &to.camera);
    carry_light(&mut current.light, &from.light, &to.light);
    carry(
        &mut current.ambient_colour_and_intensity,
        &from.ambient_colour_and_intensity,
        &to.ambient_colour_and_intensity,
    );
    for (name, material) in &mut current.materials {
        if let (Some(from), Some(to)) = (from.materials.get(name), to.materials.get(name)) {
            carry_material(material, from, to);
        }
    }
}

fn carry_camera(current: &mut CameraSettings, from: &CameraSettings, to: &CameraSettings) {
    carry(&mut current.yaw_deg, &from.yaw_deg, &to.yaw_deg);
    carry(&mut current.pitch_deg, &from.pitch_deg, &to.pitch_deg);
    carry(&mut current.distance, &from.distance, &to.distance);
}

fn carry_light(current: &mut LightSettings, from: &LightSettings, to: &LightSettings) {
    carry(&mut current.yaw_deg, &from.yaw_deg, &to.yaw_deg);
    carry(&mut current.yaw_speed, &from.yaw_speed, &to.yaw_speed);
    carry(&mut current.pitch_deg, &from.pitch_deg, &to.pitch_deg);
    carry(&mut current.pitch_speed, &from.pitch_speed, &to.pitch_speed);
    carry(&mut current.distance, &from.distance, &to.distance);
    carry(
        &mut current.colour_and_intensity,
        &from.colour_and_intensity,
        &to.colour_and_intensity,
    );
}

fn carry_material(current: &mut MaterialSettings, from: &MaterialSettings, to: &MaterialSettings) {
    carry(&mut current.diffuse, &from.diffuse, &to.diffuse);
    carry(&mut current.specular, &from.specular, &to.specular);
    carry(&mut current.emissive, &from.emissive, &to.emissive);
    carry(
        &mut current.specular_exponent,
        &from.specular_exponent,
        &to.specular_exponent,
    );
    carry(&mut current.alpha, &from.alpha, &to.alpha);
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn settings() -> Settings {
        let material = lab_scene::obj::Material::with_defaults("main_sphere");
        Settings::for_model(Vec3::splat(-1.0), Vec3::splat(1.0), &[material])
    }

    #[test]
    fn undo_puts_back_what_the_edit_changed_and_keeps_the_rest() {
        let mut history = History::default();
        let start = settings();
        let mut edited = start.clone();
        edited
            .materials
            .get_mut("main_sphere")
            .unwrap()
            .specular_exponent = 10.0;
        history.track(&start, &edited, false);
        assert!(history.unsaved());
        // The camera is orbited after the edit; undo keeps the orbit.
        let mut now = edited.clone();
        now.camera.yaw_deg = 80.0;
        assert!(history.undo(&mut now).is_none(), "values need no loading");
        assert_eq!(now.materials["main_sphere"].specular_exponent, 22.0);
        assert_eq!(now.camera.yaw_deg, 80.0);
        assert!(history.redo(&mut now).is_none());
        assert_eq!(now.materials["main_sphere"].specular_exponent, 10.0);
        assert!(!history.can_redo(), "nothing more to redo");
    }

    #[test]
    fn edits_forgotten_for_a_figure_are_still_unsaved() {
        let mut history = History::default();
        let start = settings();
        let mut edited = start.clone();
        edited.light.distance = 9.0;
        history.track(&start, &edited, false);
        let own = history.clone();
        history.forget_edits();
        assert!(history.unsaved() && !history.can_undo());
        history.restore(own);
        assert!(history.unsaved() && history.can_undo());
        history.saved();
        assert!(!history.unsaved());
    }

    #[test]
    fn a_drag_over_several_frames_is_one_edit() {
        let mut history = History::default();
        let mut previous = settings();
        for step in 1..=5 {
            let mut next = previous.clone();
            next.light.distance = step as f32;
            history.track(&previous, &next, true);
            previous = next;
        }
        history.track(&previous, &previous, false); // released
        let mut now = previous.clone();
        assert!(history.can_undo());
        history.undo(&mut now);
        assert_eq!(now.light.distance, settings().light.distance);
        assert!(!history.can_undo());
    }

    #[test]
    fn a_pick_is_an_unsaved_edit_undone_by_loading_the_one_before() {
        let mut history = History::default();
        let mut now = settings();
        let sky = || Pick::Environment("Sky".into());
        let debug = || Pick::Environment("Debug".into());
        history.picked(sky(), debug());
        assert!(history.unsaved() && history.can_undo());
        let replay = history.undo(&mut now).expect("a pick is loaded again");
        assert_eq!(replay.pick, sky());
        assert!(!history.can_redo(), "filed back once loaded");
        history.replayed(replay);
        let replay = history.redo(&mut now).expect("and redone");
        assert_eq!(replay.pick, debug());
        history.replayed(replay);
        assert!(history.can_undo() && !history.can_redo());
        history.picked(debug(), debug());
        let replay = history.undo(&mut now).unwrap();
        assert_eq!(replay.pick, sky(), "picking the same again is no edit");
    }
}
