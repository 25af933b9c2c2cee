//! The marks and the widget file that the tests and the bench read, for the programs
//! they start (the tests' `lab_step`, the bench's `bench_step`): a step binary reads
//! none of these variables. Each is set by whoever starts the program:
//!
//! - `SHADING_LAB_MARK_RELOAD`: `reload phase NAME MICROS` on stderr at each phase of
//!   a reload, MICROS the time since the Unix epoch (the clock a parent process can
//!   read too);
//! - `SHADING_LAB_MARK_PROBE`: `pixel values shown; reference R ms; gpu G ms` on stderr
//!   once the panel shows a pinned pixel's values;
//! - `SHADING_LAB_MARK_TRADE`: `trade reference ready; T ms` on stderr when the trade
//!   panel's f64 reference is ready;
//! - `SHADING_LAB_DUMP_WIDGETS=FILE`: after each frame, every interactive widget egui
//!   drew, written whole to FILE ([`widget_lines`]).
//!
//! `SHADING_LAB_MARK_FIRST_FRAME` and `SHADING_LAB_MARK_FRAMES` are the step binary's
//! own (`lab_render::marks`): measurements outside the project rely on them.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use egui::accesskit::{Action, Node, TreeUpdate};
use lab_scene::observe::{self, Observer};
use lab_window::observe::{self as window_observe, WidgetObserver};

/// Reads the four variables above and installs the watchers that print their lines
/// and write the widget file; call it before `common::run`. Nothing is installed for
/// a variable that is not set.
pub fn watch_from_environment() {
    let marks = Marks {
        reload: std::env::var_os("SHADING_LAB_MARK_RELOAD").is_some(),
        probe: std::env::var_os("SHADING_LAB_MARK_PROBE").is_some(),
        trade: std::env::var_os("SHADING_LAB_MARK_TRADE").is_some(),
    };
    if marks.reload || marks.probe || marks.trade {
        observe::install(Box::new(marks));
    }
    if let Some(path) = std::env::var_os("SHADING_LAB_DUMP_WIDGETS") {
        window_observe::install(Box::new(WidgetFile(PathBuf::from(path))));
    }
}

/// Which of the marks are asked for.
struct Marks {
    reload: bool,
    probe: bool,
    trade: bool,
}

impl Observer for Marks {
    fn reload_phase(&self, phase: &str) {
        if self.reload {
            let micros = SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |d| d.as_micros());
            eprintln!("reload phase {phase} {micros}");
        }
    }

    fn pixel_shown(&self, reference: Duration, gpu: Duration) {
        if self.probe {
            let (reference, gpu) = (ms(reference), ms(gpu));
            eprintln!("pixel values shown; reference {reference:.2} ms; gpu {gpu:.2} ms");
        }
    }

    fn trade_reference_ready(&self, took: Duration) {
        if self.trade {
            eprintln!("trade reference ready; {:.0} ms", ms(took));
        }
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

/// The widget file's path.
struct WidgetFile(PathBuf);

impl WidgetObserver for WidgetFile {
    fn widgets(&self, update: &TreeUpdate, window: egui::Vec2) {
        write_whole(&self.0, &widget_lines(update, window));
    }
}

/// The widget file's text: a line `window W H` (the window's size in points), then one
/// per interactive widget: role, rectangle in points (x0 y0 x1 y1), name, value and
/// whether it is enabled, separated by tabs.
pub fn widget_lines(update: &TreeUpdate, window: egui::Vec2) -> String {
    let mut text = format!("window\t{}\t{}\n", window.x, window.y);
    let name = |node: &Node| node.label().or(node.value()).map(str::to_string);
    let labels: std::collections::HashMap<_, _> = (update.nodes.iter())
        .filter_map(|(id, node)| name(node).map(|l| (*id, l)))
        .collect();
    for (_, node) in &update.nodes {
        let interactive =
            node.supports_action(Action::Click) || node.supports_action(Action::Focus);
        let Some(rect) = node.bounds().filter(|_| interactive) else {
            continue;
        };
        let by: Vec<&str> = (node.labelled_by().iter())
            .filter_map(|id| labels.get(id).map(String::as_str))
            .collect();
        let label = match by.is_empty() {
            true => name(node).unwrap_or_default(),
            false => by.join(" "),
        };
        let value = (node.value().map(str::to_string))
            .or(node.numeric_value().map(|v| v.to_string()))
            .unwrap_or_default();
        let [label, value] = [label, value].map(|t| t.replace(['\t', '\n'], " "));
        let role = format!("{:?}", node.role());
        let (x0, y0, x1, y1) = (rect.x0, rect.y0, rect.x1, rect.y1);
        let enabled = !node.is_disabled();
        let _ = writeln!(
            text,
            "{role}\t{x0}\t{y0}\t{x1}\t{y1}\t{label}\t{value}\t{enabled}"
        );
    }
    text
}

/// `text` to `path` through a file beside it and a rename, so that a reader never sees
/// half of it. Each frame writes it again; it is not synced to the disk, as only a
/// reader on this machine, while the window runs, wants it.
fn write_whole(path: &Path, text: &str) {
    let partial = path.with_extension("partial");
    let written = std::fs::write(&partial, text).and_then(|()| std::fs::rename(&partial, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&partial);
    }
}

#[cfg(test)]
mod tests {
    use egui::accesskit::{Node, NodeId, Rect, Role, TreeId, TreeInfo, TreeUpdate};

    use super::widget_lines;

    #[test]
    fn a_widget_line_has_its_role_rectangle_label_value_and_state() {
        let mut label = Node::new(Role::Label);
        label.set_value("Light\tyaw");
        let mut slider = Node::new(Role::Slider);
        slider.set_bounds(Rect::new(8.0, 40.0, 200.0, 58.0));
        slider.add_action(egui::accesskit::Action::Focus);
        slider.set_numeric_value(30.0);
        slider.push_labelled_by(NodeId(1));
        let mut off = Node::new(Role::Button);
        off.set_bounds(Rect::new(8.0, 60.0, 90.0, 78.0));
        off.add_action(egui::accesskit::Action::Click);
        off.set_label("Pin");
        off.set_disabled();
        // Drawn but not interactive: no line.
        let mut text = Node::new(Role::Label);
        text.set_bounds(Rect::new(0.0, 0.0, 10.0, 10.0));
        text.set_value("heading");
        let update = TreeUpdate {
            nodes: vec![
                (NodeId(1), label),
                (NodeId(2), slider),
                (NodeId(3), off),
                (NodeId(4), text),
            ],
            tree: Some(TreeInfo::new(NodeId(0))),
            tree_id: TreeId::ROOT,
            focus: NodeId(0),
        };
        let lines = widget_lines(&update, egui::vec2(960.0, 640.0));
        assert_eq!(
            lines,
            "window\t960\t640\n\
             Slider\t8\t40\t200\t58\tLight yaw\t30\ttrue\n\
             Button\t8\t60\t90\t78\tPin\t\tfalse\n"
        );
    }
}
