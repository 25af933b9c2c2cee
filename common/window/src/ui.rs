//! The 400-point panel on the left of the window: everything the original program's panel
//! had. It edits `Lab::settings` directly; what needs GL (a new model, shader or cube
//! map, a screenshot) comes back as an [`Action`] for the window to carry out.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use egui::Ui;

use lab_check::exercise::live::LiveCheck;
use lab_render::figures::{self, Figure};
use lab_render::lab::Lab;

mod history;
mod shader_status;
mod widgets;
pub use history::History;
pub use lab_scene::clock::LocalTime;
pub use shader_status::ShaderStatus;
mod editors;
mod edits;
mod environment;
mod figure_combo;
mod files;
mod format;
mod picker;
pub mod pixel_section;
mod trade;
use editors::{camera, light, materials};
pub use edits::quit_dialog;
use edits::{reset, undo_keys, Part};
use environment::environment;
use figure_combo::figure_combo;
pub use files::short_name;
use files::{files, save_and_screenshot};
pub use history::{Pick, Replay};
use widgets::Reads;

/// Width of the panel in logical pixels (egui's points), as in the original program.
pub const PANEL_WIDTH: f32 = 400.0;

pub enum Action {
    /// A model, shader, cube map or figure picked in the panel: an edit, undone as one.
    Pick(Pick),
    /// An undone or redone pick to load again, filed back in the history once loaded.
    Replay(Replay),
    SaveSettings(PathBuf),
    Screenshot,
    /// Forget the pinned pixel.
    Unpin,
    /// Close the window, after saving the settings to the path if one is given.
    Quit {
        save: Option<PathBuf>,
    },
}

/// Where Save settings and Screenshot write, under the current folder; the repository
/// ignores it, so a student's files stay out of `git status`.
pub const SAVED_FOLDER: &str = "saved";

/// What the panel remembers between frames.
pub struct UiState {
    pub models: Vec<PathBuf>,
    pub fragment_shaders: Vec<PathBuf>,
    pub environments: Vec<String>,
    /// The step's lab figures.
    pub figures: Vec<Figure>,
    pub selected_material: String,
    pub settings_path: String,
    /// The last thing a button did, shown under it.
    pub status: String,
    /// Thumbnails: GL texture to the id egui draws it with.
    pub thumbnails: HashMap<glow::Texture, egui::TextureId>,
    /// The panel's edits, for undo and redo.
    pub history: History,
    /// The shader's last build, shown under its combo.
    pub shader_status: ShaderStatus,
    /// The student asked to quit with edits not saved: the window asks what to do.
    pub asking_to_quit: bool,
    /// The figure whose A/B button showed the one shown now.
    pub compared_from: Option<String>,
    /// The path typed after Model's "Open…", while its field is open.
    pub model_to_open: Option<String>,
    /// The pinned pixel's values, which the window keeps up to date.
    pub pixel: Option<pixel_section::Shown>,
    /// The Trade section's live cost and error (nothing while it is closed).
    pub trade_live: lab_check::trade::live::Live,
}

impl UiState {
    /// The choices for the combos: the bundled files, plus any the user named.
    pub fn new(lab: &Lab) -> UiState {
        let mut models = files_in(&lab_scene::assets::assets_dir().join("models"), "obj");
        add_unique(&mut models, lab.model.data.path.clone());
        let mut fragment_shaders = step_shaders(&lab.step);
        add_unique(&mut fragment_shaders, lab.step.fragment_shader.clone());
        add_unique(&mut fragment_shaders, lab.fragment_shader().to_path_buf());
        let mut environments = lab_scene::assets::bundled_environments();
        if !environments.contains(&lab.settings.environment) {
            environments.push(lab.settings.environment.clone());
        }
        let selected_material = first_material(lab);
        let (figures, status) = match figures::list(&lab.step) {
            Ok(figures) => (figures, String::new()),
            Err(error) => (Vec::new(), format!("error: {error:#}")),
        };
        UiState {
            models,
            fragment_shaders,
            environments,
            figures,
            selected_material,
            settings_path: format!("{}/{}.toml", SAVED_FOLDER, lab.step.name),
            status,
            thumbnails: HashMap::new(),
            history: History::default(),
            shader_status: ShaderStatus::default(),
            asking_to_quit: false,
            compared_from: None,
            model_to_open: None,
            pixel: None,
            trade_live: Default::default(),
        }
    }
}

impl UiState {
    /// In an exercise the Fragment Shader combo offers no answer: the step's own shader
    /// goes; the earlier steps' (where exercises start) and the file drawn now (the
    /// exercise) stay.
    pub fn hide_answers(&mut self, lab: &Lab) {
        let drawn = lab.fragment_shader();
        let drawn = drawn.canonicalize().unwrap_or(drawn.to_path_buf());
        let own =
            (lab.step.fragment_shader.canonicalize()).unwrap_or(lab.step.fragment_shader.clone());
        self.fragment_shaders.retain(|p| *p == drawn || *p != own);
    }
}

/// The lab's favourite, "main_sphere", when the model has it.
pub fn first_material(lab: &Lab) -> String {
    let materials = &lab.settings.materials;
    let name = materials
        .keys()
        .find(|n| *n == "main_sphere")
        .or(materials.keys().next());
    name.cloned().unwrap_or_default()
}

/// Draws the panel; returns what the window must do with GL. Thumbnails are drawn for
/// the textures in `state.thumbnails` (the window registers them with egui).
/// In exercise mode, the check of the student's last good save comes under the title.
/// Everything is in one scroll area, one row under another: at any window size each
/// control has its own place and can be scrolled to (the wheel, the bar, Page Up/Down,
/// Home/End, Tab).
pub fn panel(
    ui: &mut Ui,
    state: &mut UiState,
    lab: &mut Lab,
    exercise: Option<&mut LiveCheck>,
) -> Vec<Action> {
    let mut actions = Vec::new();
    undo_keys(ui, state, lab, &mut actions);
    let before = lab.settings.clone();
    let page = scroll_keys(ui);
    let mut undo = None;
    let scroll = egui::ScrollArea::vertical()
        .auto_shrink(false)
        .scroll_bar_visibility(egui::scroll_area::ScrollBarVisibility::AlwaysVisible);
    scroll.show(ui, |ui| {
        if let Some(delta) = page {
            ui.scroll_with_delta(egui::vec2(0.0, delta));
        }
        ui.heading(lab.step.title);
        if let Some(live) = exercise {
            live.panel(ui);
        }
        let came_from = &mut state.compared_from;
        if let Some(figure) = figure_combo(ui, &state.figures, lab.figure.as_deref(), came_from) {
            actions.push(Action::Pick(Pick::Figure(figure.map(|f| f.name))));
        }
        undo = undo_row(ui, state, lab, &mut actions);
        files(ui, state, lab, &mut actions);
        sections(ui, state, lab, &mut actions);
        ui.separator();
        save_and_screenshot(ui, state, &mut actions);
        tab_into_view(ui);
    });
    let still_editing = ui.input(|i| i.pointer.any_down()) || ui.ctx().egui_wants_keyboard_input();
    state.history.track(&before, &lab.settings, still_editing);
    let replay = match undo {
        Some(true) => state.history.undo(&mut lab.settings),
        Some(false) => state.history.redo(&mut lab.settings),
        None => None,
    };
    actions.extend(replay.map(Action::Replay));
    actions
}

/// Undo, Redo and Reset all; `Some(true)` for Undo clicked, `Some(false)` for Redo.
fn undo_row(
    ui: &mut Ui,
    state: &mut UiState,
    lab: &mut Lab,
    actions: &mut Vec<Action>,
) -> Option<bool> {
    let mut undo = None;
    ui.horizontal(|ui| {
        let (can_undo, can_redo) = (state.history.can_undo(), state.history.can_redo());
        if (ui.add_enabled(can_undo, egui::Button::new("Undo")))
            .on_hover_text("Undo the last panel edit or pick (Ctrl+Z)")
            .clicked()
        {
            undo = Some(true);
        }
        if (ui.add_enabled(can_redo, egui::Button::new("Redo")))
            .on_hover_text("Redo it (Ctrl+Shift+Z)")
            .clicked()
        {
            undo = Some(false);
        }
        if ui
            .button("Reset all")
            .on_hover_text(
                "Every value back to the step's (or the figure's) own; Undo brings yours back",
            )
            .clicked()
        {
            reset(state, lab, Part::All, actions);
        }
    });
    undo
}

/// The sections of values, each under its header.
fn sections(ui: &mut Ui, state: &mut UiState, lab: &mut Lab, actions: &mut Vec<Action>) {
    let reads = Reads {
        program: &lab.program,
        shader: &short_name(&lab.reloader.fragment),
    };
    let mut reset_light = false;
    section(ui, "Light", |ui| {
        light(ui, &reads, &mut lab.settings);
        reset_light = ui.button("Reset light").clicked();
    });
    section(ui, "Environment", |ui| {
        let cube_map = (lab.program.samples_cube_map(), lab.environment.is_loading());
        environment(ui, &reads, state, &mut lab.settings, cube_map, actions)
    });
    section(ui, "Camera", |ui| camera(ui, &mut lab.settings));
    let mut reset_material = false;
    section(ui, "Materials", |ui| {
        reset_material = materials(ui, &reads, state, &mut lab.settings, &lab.model)
    });
    section(ui, "Mouse and keys", keys);
    trade::section(ui, lab, &mut state.trade_live);
    // Last, so that pinning a pixel moves nothing above it.
    section(ui, "Pixel", |ui| {
        if pixel_section::pixel(ui, state.pixel.as_ref()) {
            actions.push(Action::Unpin);
        }
    });
    if reset_light {
        reset(state, lab, Part::Light, actions);
    }
    if reset_material {
        reset(state, lab, Part::Material, actions);
    }
}

/// Tab moves the focus to the next control: the panel scrolls to show it.
fn tab_into_view(ui: &mut Ui) {
    if !ui.input(|i| i.key_pressed(egui::Key::Tab)) {
        return;
    }
    let focused = ui.ctx().memory(|m| m.focused());
    if let Some(response) = focused.and_then(|id| ui.ctx().read_response(id)) {
        ui.scroll_to_rect(response.rect, None);
    }
}

/// How far Page Up/Down, Home and End scroll the panel (points, up positive), unless a
/// text field takes the keys.
fn scroll_keys(ui: &mut Ui) -> Option<f32> {
    // Only a text field takes them: a button that Tab focused does not.
    if ui.ctx().text_edit_focused() {
        return None;
    }
    let page = ui.available_height() * 0.8;
    ui.input_mut(|i| {
        let mut take = |key| i.consume_key(egui::Modifiers::NONE, key);
        [
            (egui::Key::PageDown, -page),
            (egui::Key::PageUp, page),
            (egui::Key::End, -1e9),
            (egui::Key::Home, 1e9),
        ]
        .into_iter()
        .find(|(key, _)| take(*key))
        .map(|(_, delta)| delta)
    })
}

/// A section of the panel, open at the start.
fn section(ui: &mut Ui, title: &str, add_contents: impl FnOnce(&mut Ui)) {
    egui::CollapsingHeader::new(title)
        .default_open(true)
        .show(ui, add_contents);
}

/// What the mouse and the keys do in the 3D view (`--help` and the README say the same).
fn keys(ui: &mut Ui) {
    let (rows, notes): (Vec<&str>, Vec<&str>) =
        (lab_scene::cli::CONTROLS.lines()).partition(|line| line.starts_with("  "));
    egui::Grid::new("keys").num_columns(2).show(ui, |ui| {
        for row in rows {
            let (keys, what) = row.trim().split_once("  ").unwrap_or((row, ""));
            ui.small(keys);
            ui.small(what.trim());
            ui.end_row();
        }
    });
    for note in notes.into_iter().skip(1) {
        ui.small(note);
    }
}

fn files_in(folder: &Path, extension: &str) -> Vec<PathBuf> {
    lab_scene::files::with_extension(folder, extension).unwrap_or_default()
}

/// The fragment shaders of the steps up to this one, step 1 first.
fn step_shaders(step: &lab_render::Step) -> Vec<PathBuf> {
    (step.lineage().into_iter())
        .map(|step| step.fragment_shader)
        .map(|p| p.canonicalize().unwrap_or(p))
        .collect()
}

fn add_unique(list: &mut Vec<PathBuf>, path: PathBuf) {
    let path = path.canonicalize().unwrap_or(path);
    if !list.contains(&path) {
        list.push(path);
    }
}
