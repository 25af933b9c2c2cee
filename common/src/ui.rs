//! The 400-point panel on the left of the window: everything the original program's panel
//! had. It edits `Lab::settings` directly; what needs GL (a new model, shader or cube
//! map, a screenshot) comes back as an [`Action`] for the window to carry out.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use egui::{ComboBox, DragValue, RichText, Slider, Ui};

use crate::exercise::live::LiveCheck;
use crate::figures::{self, Figure};
use crate::lab::{self, Lab};
use crate::settings::{CameraSettings, LightSettings, MaterialSettings, Settings};

/// Width of the panel in logical pixels (egui's points), as in the original program.
pub const PANEL_WIDTH: f32 = 400.0;

pub enum Action {
    LoadModel(PathBuf),
    LoadFragmentShader(PathBuf),
    LoadEnvironment(String),
    SaveSettings(PathBuf),
    Screenshot,
    /// A lab figure, or `None` for the step's default view.
    ShowFigure(Option<Figure>),
}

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
}

impl UiState {
    /// The choices for the combos: the bundled files, plus any the user named.
    pub fn new(lab: &Lab) -> UiState {
        let mut models = files_in(&lab::assets_dir().join("models"), "obj");
        add_unique(&mut models, lab.model.data.path.clone());
        let mut fragment_shaders = step_shaders();
        add_unique(&mut fragment_shaders, lab.step.fragment_shader.clone());
        add_unique(&mut fragment_shaders, lab.fragment_shader().to_path_buf());
        let mut environments = lab::bundled_environments();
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
            settings_path: format!("{}.toml", lab.step.name),
            status,
            thumbnails: HashMap::new(),
        }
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

/// The Figure combo: the lab's figures for this step, or none (the step's default), with
/// the chosen figure's caption under it. Returns a new choice.
fn figure_combo(ui: &mut Ui, figures: &[Figure], current: Option<&str>) -> Option<Option<Figure>> {
    if figures.is_empty() {
        return None;
    }
    let shown = figures.iter().find(|f| Some(f.name.as_str()) == current);
    let mut choice = None;
    ComboBox::from_label("Figure")
        .width(260.0)
        .selected_text(shown.map_or("none: the step's default", |f| f.title.as_str()))
        .show_ui(ui, |ui| {
            if ui
                .selectable_label(current.is_none(), "none: the step's default")
                .clicked()
            {
                choice = Some(None);
            }
            for figure in figures {
                let selected = current == Some(figure.name.as_str());
                if ui.selectable_label(selected, &figure.title).clicked() {
                    choice = Some(Some(figure.clone()));
                }
            }
        });
    if let Some(figure) = shown {
        ui.label(RichText::new(&figure.caption).small());
    }
    choice.filter(|new| new.as_ref().map(|f| f.name.as_str()) != current)
}

/// Draws the panel; returns what the window must do with GL. Thumbnails are drawn for
/// the textures in `state.thumbnails` (the window registers them with egui).
/// In exercise mode, the check of the student's last good save comes under the title.
pub fn panel(
    ui: &mut Ui,
    state: &mut UiState,
    lab: &mut Lab,
    exercise: Option<&mut LiveCheck>,
) -> Vec<Action> {
    let mut actions = Vec::new();
    ui.heading(lab.step.title);
    if let Some(live) = exercise {
        live.panel(ui);
    }
    if let Some(figure) = figure_combo(ui, &state.figures, lab.figure.as_deref()) {
        actions.push(Action::ShowFigure(figure));
    }
    shader_error(ui, lab);
    egui::ScrollArea::vertical().show(ui, |ui| {
        files(ui, state, lab, &mut actions);
        section(ui, "Light", |ui| light(ui, &mut lab.settings.light));
        section(ui, "Environment", |ui| {
            let sampled = lab.program.samples_cube_map();
            environment(ui, state, &mut lab.settings, sampled, &mut actions)
        });
        section(ui, "Camera", |ui| camera(ui, &mut lab.settings.camera));
        section(ui, "Materials", |ui| materials(ui, state, lab));
        ui.separator();
        save_and_screenshot(ui, state, &mut actions);
        section(ui, "Mouse and keys", keys);
    });
    actions
}

/// A section of the panel, open at the start.
fn section(ui: &mut Ui, title: &str, add_contents: impl FnOnce(&mut Ui)) {
    egui::CollapsingHeader::new(title)
        .default_open(true)
        .show(ui, add_contents);
}

/// The last reload's error, in red, while the last good shader draws.
fn shader_error(ui: &mut Ui, lab: &Lab) {
    let Some(error) = &lab.reloader.error else {
        return;
    };
    ui.label(
        RichText::new("Shader error (the last good shader is drawing):").color(egui::Color32::RED),
    );
    ui.label(
        RichText::new(error)
            .monospace()
            .small()
            .color(egui::Color32::LIGHT_RED),
    );
}

/// The Model and Fragment Shader combos.
fn files(ui: &mut Ui, state: &UiState, lab: &Lab, actions: &mut Vec<Action>) {
    let current_model = lab.model.data.path.clone();
    if let Some(path) = path_combo(ui, "Model", &state.models, &current_model) {
        actions.push(Action::LoadModel(path));
    }
    let current_shader = lab.fragment_shader().to_path_buf();
    if let Some(path) = path_combo(
        ui,
        "Fragment Shader",
        &state.fragment_shaders,
        &current_shader,
    ) {
        actions.push(Action::LoadFragmentShader(path));
    }
}

fn light(ui: &mut Ui, light: &mut LightSettings) {
    angle(ui, "Yaw", &mut light.yaw_deg);
    ui.add(Slider::new(&mut light.yaw_speed, -360.0..=360.0).text("Yaw speed (°/s)"));
    angle(ui, "Pitch", &mut light.pitch_deg);
    ui.add(Slider::new(&mut light.pitch_speed, -360.0..=360.0).text("Pitch speed (°/s)"));
    ui.add(
        DragValue::new(&mut light.distance)
            .speed(0.01)
            .range(0.0..=f32::MAX)
            .prefix("Distance "),
    );
    colour(ui, "Colour and intensity", &mut light.colour_and_intensity);
}

/// The ambient light and the cube map (`sampled`: whether the shader reads it).
fn environment(
    ui: &mut Ui,
    state: &UiState,
    settings: &mut Settings,
    sampled: bool,
    actions: &mut Vec<Action>,
) {
    colour(
        ui,
        "Ambient light",
        &mut settings.ambient_colour_and_intensity,
    );
    let current = settings.environment.clone();
    ComboBox::from_label("Environment map")
        .selected_text(current.clone())
        .show_ui(ui, |ui| {
            for name in &state.environments {
                if ui.selectable_label(*name == current, name).clicked() && *name != current {
                    actions.push(Action::LoadEnvironment(name.clone()));
                }
            }
        });
    if !sampled {
        ui.weak("This shader does not sample the cube map: it is loaded when one does.");
    }
}

fn camera(ui: &mut Ui, camera: &mut CameraSettings) {
    angle(ui, "Yaw", &mut camera.yaw_deg);
    ui.add(Slider::new(&mut camera.pitch_deg, -89.0..=89.0).text("Pitch"));
    ui.add(
        DragValue::new(&mut camera.distance)
            .speed(0.01)
            .range(1.0..=f32::MAX)
            .prefix("Distance "),
    );
}

/// Pick a material, edit it, and see its texture maps.
fn materials(ui: &mut Ui, state: &mut UiState, lab: &mut Lab) {
    let materials = &mut lab.settings.materials;
    ComboBox::from_label("Material")
        .selected_text(state.selected_material.clone())
        .show_ui(ui, |ui| {
            for name in materials.keys() {
                ui.selectable_value(&mut state.selected_material, name.clone(), name);
            }
        });
    if let Some(material) = materials.get_mut(&state.selected_material) {
        material_editor(ui, material);
    }
    let model = &lab.model;
    let Some(index) = (model.materials().iter()).position(|m| m.name == state.selected_material)
    else {
        return;
    };
    ui.horizontal_wrapped(|ui| {
        for (label, texture) in model.textures_of(index) {
            let Some(&id) = state.thumbnails.get(&texture) else {
                continue;
            };
            ui.vertical(|ui| {
                ui.image((id, egui::vec2(64.0, 64.0)));
                ui.small(label);
            });
        }
    });
}

fn save_and_screenshot(ui: &mut Ui, state: &mut UiState, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        ui.text_edit_singleline(&mut state.settings_path);
        if ui.button("Save settings").clicked() {
            actions.push(Action::SaveSettings(PathBuf::from(&state.settings_path)));
        }
    });
    if ui
        .button("Screenshot")
        .on_hover_text("Writes the 3D view as a PNG (F12) and its settings beside it")
        .clicked()
    {
        actions.push(Action::Screenshot);
    }
    if !state.status.is_empty() {
        ui.small(&state.status);
    }
}

/// What the mouse and the keys do in the 3D view (`--help` and the README say the same).
fn keys(ui: &mut Ui) {
    let (rows, notes): (Vec<&str>, Vec<&str>) =
        (crate::cli::CONTROLS.lines()).partition(|line| line.starts_with("  "));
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

fn material_editor(ui: &mut Ui, material: &mut MaterialSettings) {
    colour(ui, "Diffuse", &mut material.diffuse);
    colour(ui, "Specular", &mut material.specular);
    colour(ui, "Emissive", &mut material.emissive);
    ui.add(Slider::new(&mut material.alpha, 0.0..=1.0).text("Alpha"));
    ui.add(
        Slider::new(&mut material.specular_exponent, 1.0..=2000.0)
            .logarithmic(true)
            .text("Specular exponent"),
    );
}

/// A linear RGB colour: a picker, and the numbers (which may go above 1 for intensity).
fn colour(ui: &mut Ui, label: &str, value: &mut glam::Vec3) {
    ui.horizontal(|ui| {
        let mut rgb = value.to_array();
        let mut clamped = rgb.map(|c| c.clamp(0.0, 1.0));
        if ui.color_edit_button_rgb(&mut clamped).changed() {
            rgb = clamped;
        }
        for c in &mut rgb {
            ui.add(
                DragValue::new(c)
                    .speed(0.005)
                    .range(0.0..=f32::MAX)
                    .max_decimals(3),
            );
        }
        ui.label(label);
        *value = glam::Vec3::from_array(rgb);
    });
}

fn angle(ui: &mut Ui, label: &str, degrees: &mut f32) {
    ui.add(
        DragValue::new(degrees)
            .speed(0.5)
            .suffix("°")
            .prefix(format!("{label} ")),
    );
}

/// A combo of files shown by name; returns the one picked if it differs.
fn path_combo(ui: &mut Ui, label: &str, choices: &[PathBuf], current: &Path) -> Option<PathBuf> {
    let current = current.canonicalize().unwrap_or(current.to_path_buf());
    let current = current.as_path();
    let mut picked = None;
    ComboBox::from_label(label)
        .selected_text(short_name(current))
        .width(260.0)
        .show_ui(ui, |ui| {
            for path in choices {
                if ui
                    .selectable_label(path == current, short_name(path))
                    .clicked()
                    && path != current
                {
                    picked = Some(path.clone());
                }
            }
        });
    picked
}

/// `step05_specular/shaders/fragment.glsl` rather than a long absolute path.
fn short_name(path: &Path) -> String {
    let parts: Vec<_> = path.components().rev().take(3).collect();
    let tail: PathBuf = parts.into_iter().rev().collect();
    tail.display().to_string()
}

fn files_in(folder: &Path, extension: &str) -> Vec<PathBuf> {
    crate::files::with_extension(folder, extension).unwrap_or_default()
}

/// Every step's fragment shader, found beside `common` in the workspace.
fn step_shaders() -> Vec<PathBuf> {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    (crate::exercise::mistakes::step_folders(&workspace).into_iter())
        .map(|folder| folder.join("shaders/fragment.glsl"))
        .map(|p| p.canonicalize().unwrap_or(p))
        .collect()
}

fn add_unique(list: &mut Vec<PathBuf>, path: PathBuf) {
    let path = path.canonicalize().unwrap_or(path);
    if !list.contains(&path) {
        list.push(path);
    }
}
