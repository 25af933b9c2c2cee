//! A test hook, read in one place: with `SHADING_LAB_DUMP_WIDGETS=FILE` the window writes,
//! after each frame, every interactive widget egui drew (role, rectangle in points, name,
//! value, enabled) to FILE, so that window tests can find controls by their label and check that none
//! overlaps another. egui's AccessKit tree holds exactly that; it is built only then.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use egui::accesskit::{Action, TreeUpdate};

/// The file named by the variable, if it is set.
pub fn path() -> Option<PathBuf> {
    std::env::var_os("SHADING_LAB_DUMP_WIDGETS").map(PathBuf::from)
}

/// Writes the widgets of `update` and the window's size in points to `path`, whole: a
/// reader never sees half a file.
pub fn write(path: &Path, update: &TreeUpdate, window: egui::Vec2) {
    let mut text = format!("window\t{}\t{}\n", window.x, window.y);
    let name = |node: &egui::accesskit::Node| node.label().or(node.value()).map(str::to_string);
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
    let partial = path.with_extension("partial");
    if std::fs::write(&partial, text).is_ok() {
        let _ = std::fs::rename(&partial, path);
    }
}
