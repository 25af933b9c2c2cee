//! The panel's widgets as the test hook writes them (`SHADING_LAB_DUMP_WIDGETS=FILE`, set
//! on `lab_step`, which installs the testkit's watcher: common/testkit/src/watch.rs; a
//! step binary writes no such file): each interactive widget's role, rectangle in points,
//! name and value. Window tests find controls by name with it, rather than by fixed
//! coordinates, and check that no two overlap.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::display::Session;

/// One widget.
#[derive(Clone, Debug, PartialEq)]
pub struct Widget {
    /// AccessKit's role: `Button`, `Slider`, `SpinButton`, `Label`, `ComboBox`, …
    pub role: String,
    /// `[x0, y0, x1, y1]` in points.
    pub rect: [f32; 4],
    pub name: String,
    pub value: String,
    pub enabled: bool,
}

impl Widget {
    /// The centre in the window's pixels at `scale`.
    pub fn centre(&self, scale: f32) -> (i32, i32) {
        let [x0, y0, x1, y1] = self.rect;
        (
            ((x0 + x1) * 0.5 * scale).round() as i32,
            ((y0 + y1) * 0.5 * scale).round() as i32,
        )
    }

    fn area(&self) -> f32 {
        let [x0, y0, x1, y1] = self.rect;
        (x1 - x0).max(0.0) * (y1 - y0).max(0.0)
    }

    /// Whether it lies wholly inside `[x0, y0, x1, y1]`.
    pub fn inside(&self, [x0, y0, x1, y1]: [f32; 4]) -> bool {
        let r = self.rect;
        r[0] >= x0 - 0.5 && r[1] >= y0 - 0.5 && r[2] <= x1 + 0.5 && r[3] <= y1 + 0.5
    }

    /// Whether the two share more than a hairline.
    pub fn overlaps(&self, other: &Widget) -> bool {
        let (a, b) = (self.rect, other.rect);
        let width = a[2].min(b[2]) - a[0].max(b[0]);
        let height = a[3].min(b[3]) - a[1].max(b[1]);
        width > 0.5 && height > 0.5
    }
}

/// The widgets of one frame, and the window's size in points.
#[derive(Clone, Debug)]
pub struct Widgets {
    pub window: [f32; 2],
    pub list: Vec<Widget>,
}

impl Widgets {
    /// Reads the hook's file; `None` while there is none.
    pub fn read(path: &Path) -> Option<Widgets> {
        let text = std::fs::read_to_string(path).ok()?;
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next()?.split('\t').collect();
        let window = [header.get(1)?.parse().ok()?, header.get(2)?.parse().ok()?];
        let list = lines
            .filter_map(|line| {
                let fields: Vec<&str> = line.split('\t').collect();
                let number = |i: usize| fields.get(i)?.parse::<f32>().ok();
                Some(Widget {
                    role: fields.first()?.to_string(),
                    rect: [number(1)?, number(2)?, number(3)?, number(4)?],
                    name: fields.get(5).unwrap_or(&"").to_string(),
                    value: fields.get(6).unwrap_or(&"").to_string(),
                    enabled: fields.get(7) != Some(&"false"),
                })
            })
            .filter(|w| w.area() > 0.0)
            .collect();
        Some(Widgets { window, list })
    }

    /// The panel's widgets (left of `panel_width`), scroll bars aside, top to bottom.
    pub fn panel(&self, panel_width: f32) -> Vec<Widget> {
        let mut panel: Vec<Widget> = (self.list.iter())
            .filter(|w| w.rect[0] < panel_width && w.role != "ScrollBar")
            .cloned()
            .collect();
        panel.sort_by(|a, b| {
            let key = |w: &Widget| (w.rect[1], w.rect[0]);
            key(a).partial_cmp(&key(b)).unwrap()
        });
        panel
    }

    /// The first widget of `role` whose name contains `name`.
    pub fn find(&self, role: &str, name: &str) -> Option<&Widget> {
        (self.list.iter()).find(|w| w.role == role && w.name.contains(name))
    }

    /// The pairs of the panel's widgets that overlap.
    pub fn overlapping(&self, panel_width: f32) -> Vec<(Widget, Widget)> {
        let panel = self.panel(panel_width);
        let mut pairs = Vec::new();
        for (i, a) in panel.iter().enumerate() {
            for b in &panel[i + 1..] {
                if a.overlaps(b) {
                    pairs.push((a.clone(), b.clone()));
                }
            }
        }
        pairs
    }
}

/// A window's hook file, read while a [`Session`] drives it: controls found by name,
/// scrolled into view and clicked where they are.
pub struct Hook {
    pub path: PathBuf,
    /// The window's scale factor: points to pixels.
    pub scale: f32,
}

impl Hook {
    /// The hook's file in `dir`; `command` (`lab_step`'s) gets the variable that turns
    /// it on.
    pub fn on(command: &mut Command, dir: &Path, scale: f32) -> Hook {
        let path = dir.join("widgets.tsv");
        let _ = std::fs::remove_file(&path);
        command.env("SHADING_LAB_DUMP_WIDGETS", &path);
        Hook { path, scale }
    }

    /// The widgets of the last frame (`Session`'s clicks and keys wait for the window
    /// to be idle; after a bare `xdotool`, `settle` first).
    pub fn widgets(&self, _s: &Session) -> Widgets {
        Widgets::read(&self.path).expect("the window writes its widgets")
    }

    /// The widget of `role` named `name` (in part); panics with all of them if none is.
    pub fn find(&self, s: &Session, role: &str, name: &str) -> Widget {
        let widgets = self.widgets(s);
        match widgets.find(role, name) {
            Some(widget) => widget.clone(),
            None => panic!("no {role} named {name:?} in {:#?}", widgets.list),
        }
    }

    pub fn click(&self, s: &Session, widget: &Widget) {
        let (x, y) = widget.centre(self.scale);
        s.click(x, y);
    }

    /// Page Down from the top until the widget is wholly in the panel's view; it, there.
    pub fn scroll_to(&self, s: &Session, role: &str, name: &str) -> Widget {
        s.key("Home");
        for _ in 0..40 {
            let widgets = self.widgets(s);
            let view = [0.0, 0.0, PANEL_WIDTH, widgets.window[1]];
            let found = widgets.find(role, name).cloned();
            if let Some(widget) = found.filter(|w| w.inside(view)) {
                return widget;
            }
            s.key("Next");
        }
        panic!("Page Down never brings the {role} {name:?} into view");
    }

    /// [`Hook::scroll_to`] and click it.
    pub fn press(&self, s: &Session, role: &str, name: &str) -> Widget {
        let widget = self.scroll_to(s, role, name);
        self.click(s, &widget);
        widget
    }

    /// The widgets of `role` on the row of the label `label` (scrolled into view), left
    /// to right: a combo or the fields before their label.
    pub fn row(&self, s: &Session, label: &str, role: &str) -> Vec<Widget> {
        let label = self.scroll_to(s, "Label", label);
        let widgets = self.widgets(s);
        let mut row: Vec<Widget> = (widgets.list.into_iter())
            .filter(|w| w.role == role && w.rect[1] < label.rect[3] && w.rect[3] > label.rect[1])
            .collect();
        row.sort_by(|a, b| a.rect[0].partial_cmp(&b.rect[0]).unwrap());
        row
    }

    /// Opens the combo named `combo` and picks the item that says `choice` (in part).
    pub fn pick(&self, s: &Session, combo: &str, choice: &str) {
        let combo = self.press(s, "ComboBox", combo);
        let widgets = self.widgets(s);
        let item = (widgets.list.iter())
            .find(|w| w.role != "Label" && w.name.contains(choice) && w.rect[1] > combo.rect[1])
            .unwrap_or_else(|| panic!("no {choice:?} in the list: {:#?}", widgets.list));
        self.click(s, item);
    }

    /// Whether a label that says `text` (in part) is in the window now.
    pub fn says(&self, s: &Session, text: &str) -> bool {
        (self.widgets(s).list.iter()).any(|w| w.role == "Label" && w.name.contains(text))
    }
}

/// The panel's width in points.
pub const PANEL_WIDTH: f32 = 400.0;
