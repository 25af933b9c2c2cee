//! The command line every step binary shares.

use std::path::PathBuf;

use anyhow::Result;
use clap::Parser;

use crate::settings::{check_size, Settings, DEFAULT_SIZE, MAX_SIDE};
use crate::settings_file;

/// What the mouse and the keys do in the window, for `--help` and the panel.
macro_rules! controls {
    () => {
        "In the window (over the 3D view):
  left-drag     orbit the camera around the model
  left-click    pin that pixel: the panel's Pixel section shows its terms
  right-drag    move the camera nearer or farther
  mouse wheel   zoom: the same, in steps
  R             reset the view to the one the window opened with
  Space         stop or restart the light's animation (the panel's speeds)
  F5            reload the shaders from disk, even unchanged (an exercise: check again)
  F12           screenshot, as the panel's button
  Ctrl+Z        undo a panel edit (Ctrl+Shift+Z redoes it)
  Esc           close a pop-up; else quit (asking first if panel edits are unsaved)
While a text field in the panel has the focus, keys go to it (Ctrl+V pastes, Esc leaves it)."
    };
}

/// The window's mouse and keys (see `--help`).
pub const CONTROLS: &str = controls!();

#[derive(Parser, Clone, Debug, Default)]
// The headless renders, which --time-limit needs one of.
#[command(group(clap::ArgGroup::new("headless").multiple(true).args(["screenshot", "stats", "probe"])))]
#[command(
    about = "One step of the Shading Lab: a shader ball lit by the step's fragment shader.",
    long_about = "One step of the Shading Lab: a shader ball lit by the step's fragment shader.\n\n\
        With a display, opens a window with the lab's panel on the left and the 3D view on \
        the right. Edit the step's shaders/fragment.glsl while it runs: a save shows at once.\n\
        Without a display, use --screenshot PATH to render one frame to a PNG.\n\
        To write the step's shader yourself: --exercise (the panel checks each save), or \
        --check FILE to check a file.",
    after_help = concat!(
        controls!(),
        "\n\nAngles are in degrees; distances in model units (the defaults are scaled to the model)."
    )
)]
pub struct Options {
    /// Render one frame without a window, write it to PATH as a PNG, and exit (no display needed).
    #[arg(long, value_name = "PATH")]
    pub screenshot: Option<PathBuf>,

    /// Size of the window in logical pixels (the desktop's scale factor multiplies them),
    /// or of a --screenshot in pixels, WIDTHxHEIGHT [default: 960x640]. The 3D view is the
    /// window less the 400-point panel.
    // Hyphen values are taken, so that `-5x5` is this flag's bad value, not a flag.
    #[arg(long, value_name = "WxH", value_parser = parse_size, allow_hyphen_values = true)]
    pub size: Option<Size>,

    /// Show one of the lab's figures for this step (its settings and shader, from the
    /// step's figures/ folder); --settings, the other flags and --set apply after it.
    #[arg(long, value_name = "NAME")]
    pub figure: Option<String>,

    /// List this step's figures, a line each, and exit.
    #[arg(long, conflicts_with_all = SCENE_FLAGS)]
    pub list_figures: bool,

    /// Load the scene (camera, light, materials, shader, size…) from a TOML settings file,
    /// as saved by the UI; any key may be left out.
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,

    /// Override one setting, e.g. --set material.main_sphere.specular_exponent=0 or
    /// --set light.distance=0 (repeatable; applied after --settings and the other flags).
    /// The key is TOML's: quote a name with a dot, materials."Material.001".alpha=0.5.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,

    /// Print the step's quantities at pixel X,Y (origin top-left, of the image --screenshot
    /// would write at --size), one `name = value` a line: the reference's terms of the
    /// step's shader, then what the GPU drew there (`gpu`, linear) and on screen (`screen`,
    /// 8-bit sRGB). Renders headless, with or without --screenshot.
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel, allow_hyphen_values = true)]
    pub probe: Option<[u32; 2]>,

    /// Render headless into a linear float target and print the frame's min / max / mean
    /// and its count of non-finite pixels (with or without --screenshot).
    #[arg(long)]
    pub stats: bool,

    /// Draw with a variant of one of the lab's speed–accuracy trades, NAME=VARIANT, e.g.
    /// --trade encoding=pow (repeatable); --trade list lists this step's, the lab's marked.
    /// With --stats, prints the frame's error against the f64 reference and its cost.
    #[arg(long, value_name = "NAME=VARIANT")]
    pub trade: Vec<String>,

    /// OBJ file to load instead of the bundled shader ball (its .mtl and textures beside it).
    #[arg(long, value_name = "PATH")]
    pub model: Option<PathBuf>,

    /// Environment cube map: a folder with posx negx posy negy posz negz (.png or .jpg),
    /// or a bundled one's bare name (Sky, Debug, None) when no such folder exists.
    #[arg(long, value_name = "NAME|DIR")]
    pub envmap: Option<String>,

    /// Fragment shader file to use with this step's setup instead of the step's own.
    #[arg(long, value_name = "PATH")]
    pub fragment_shader: Option<PathBuf>,

    /// Camera orbit yaw, as in the lab: the camera orbits the world origin and looks at the model's centre [default: -25].
    #[arg(long, value_name = "DEG", allow_negative_numbers = true, value_parser = parse_finite)]
    pub camera_yaw: Option<f32>,

    /// Camera orbit pitch, clamped (with a warning) to ±89 [default: -35].
    #[arg(long, value_name = "DEG", allow_negative_numbers = true, value_parser = parse_finite)]
    pub camera_pitch: Option<f32>,

    /// Camera distance from the world origin, at least 1 (or the model's size, if less) [default: 3.1 × |centre − bounding-box min|].
    #[arg(long, value_name = "D", allow_negative_numbers = true, value_parser = parse_finite)]
    pub camera_distance: Option<f32>,

    /// Light orbit yaw around the model's centre [default: 25].
    #[arg(long, value_name = "DEG", allow_negative_numbers = true, value_parser = parse_finite)]
    pub light_yaw: Option<f32>,

    /// Light orbit pitch [default: -75].
    #[arg(long, value_name = "DEG", allow_negative_numbers = true, value_parser = parse_finite)]
    pub light_pitch: Option<f32>,

    /// Light distance from the model's centre [default: 1.3 × half the bounding-box diagonal].
    #[arg(long, value_name = "D", allow_negative_numbers = true, value_parser = parse_finite)]
    pub light_distance: Option<f32>,

    /// Exercise mode: write this step's shader yourself. Opens exercises/STEP.glsl (made
    /// from the previous step's shader if it does not exist; never overwritten) with hot
    /// reload, and the panel checks each good save against the step's own shader.
    #[arg(long, conflicts_with_all = ["fragment_shader", "screenshot", "stats", "probe"])]
    pub exercise: bool,

    /// Check a fragment shader against this step's own on the check views: prints a table,
    /// writes heat maps and a report, and exits 0 only when every view passes. It uses the
    /// check's own scene and size, so it takes no other flag but --report.
    #[arg(long, value_name = "FILE", conflicts_with_all = SCENE_FLAGS, conflicts_with = "list_figures")]
    pub check: Option<PathBuf>,

    /// With --check: the folder for the report and heat maps [default: NAME-check beside FILE].
    #[arg(long, value_name = "DIR", requires = "check")]
    pub report: Option<PathBuf>,

    /// Internal, for --check: render FILE on the check views into DIR, one PNG each.
    #[arg(long, num_args = 2, value_names = ["FILE", "DIR"], hide = true)]
    pub check_render: Vec<PathBuf>,

    /// Close the window after N frames (for scripted checks).
    #[arg(long, value_name = "N", allow_hyphen_values = true, conflicts_with_all = ["screenshot", "stats", "probe"])]
    pub frames: Option<u64>,

    /// With --frames: after the last frame, write the window's 3D view, read back from
    /// its framebuffer, to PATH as a PNG (to check it against --screenshot). It holds the
    /// view's physical pixels: at a scale factor of 2, twice its logical width and height.
    #[arg(long, value_name = "PATH", requires = "frames")]
    pub window_capture: Option<PathBuf>,

    /// With --screenshot, --stats or --probe: the most seconds loading the scene and
    /// building the shader may take, and each frame drawn for each million pixels of
    /// --size, before the render is stopped, as --check stops a runaway shader; 0 for no
    /// limit [default: 20].
    #[arg(
        long,
        value_name = "SECONDS",
        requires = "headless",
        allow_hyphen_values = true
    )]
    pub time_limit: Option<u64>,
}

/// The scene's and the render's flags, which `--check` (its own scene and size) and
/// `--list-figures` do not use: given with one of them, each is an error naming both
/// flags rather than a flag dropped without a word.
const SCENE_FLAGS: [&str; 19] = [
    "screenshot",
    "stats",
    "probe",
    "size",
    "figure",
    "settings",
    "set",
    "model",
    "envmap",
    "fragment_shader",
    "camera_yaw",
    "camera_pitch",
    "camera_distance",
    "light_yaw",
    "light_pitch",
    "light_distance",
    "exercise",
    "frames",
    "time_limit",
];

/// A width and height in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Size {
    pub width: u32,
    pub height: u32,
}

impl Default for Size {
    fn default() -> Self {
        let [width, height] = DEFAULT_SIZE;
        Size { width, height }
    }
}

/// `X,Y`: a pixel's column and row.
fn parse_pixel(text: &str) -> Result<[u32; 2], String> {
    let parse = |part: &str| part.trim().parse::<u32>();
    match text.split_once(',') {
        Some((x, y)) => match (parse(x), parse(y)) {
            (Ok(x), Ok(y)) => Ok([x, y]),
            _ if [x, y].iter().any(|p| p.trim().starts_with('-')) => Err(format!(
                "'{text}' is outside the image: X and Y count from 0 at its top-left \
                 corner, e.g. --probe 480,320"
            )),
            _ => Err(format!(
                "'{text}' is not a pixel: write two whole numbers X,Y, e.g. --probe 480,320"
            )),
        },
        None => Err(format!(
            "'{text}' is not a pixel: write X,Y with a comma, e.g. --probe 480,320"
        )),
    }
}

pub fn parse_size(text: &str) -> Result<Size, String> {
    let error = || format!("`{text}` is not a size: write WIDTHxHEIGHT, e.g. 960x640");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(error)?;
    // As u64 first, so that a side too large for a u32 is named as too large.
    let side = |s: &str| -> Result<u32, String> {
        if s.trim().starts_with('-') && s.trim()[1..].parse::<u64>().is_ok() {
            return Err(format!(
                "`{text}`: a side of {} pixels: each side must be 1 to {MAX_SIDE}",
                s.trim()
            ));
        }
        let side: u64 = s.trim().parse().map_err(|_| error())?;
        u32::try_from(side).map_err(|_| {
            format!(
                "`{text}`: a side of {side} pixels is too large: each side must be 1 to {MAX_SIDE}"
            )
        })
    };
    let (width, height) = (side(w)?, side(h)?);
    check_size([width, height])?;
    Ok(Size { width, height })
}

/// A number that is finite: `nan` or `inf` would draw an empty or all-NaN frame. One
/// outside its setting's range is clamped, with a warning, by [`Options::apply`].
fn parse_finite(text: &str) -> Result<f32, String> {
    let value: f32 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if !value.is_finite() {
        return Err(format!("`{text}` is not a finite number"));
    }
    Ok(value)
}

impl Options {
    /// Options for a headless render of this size with everything else at its default.
    pub fn with_size(width: u32, height: u32) -> Options {
        Options {
            size: Some(Size { width, height }),
            ..Options::default()
        }
    }

    /// Applies the flags to the scene: placement and environment, then each `--set`.
    /// A value outside its setting's range is clamped to it; [`Options::apply_noting`]
    /// says so.
    pub fn apply(&self, settings: Settings) -> Result<Settings> {
        self.apply_noting(settings, &mut Vec::new())
    }

    /// [`Options::apply`], with a warning in `warnings` for each value clamped to its
    /// range, naming the flag or the `--set`.
    pub fn apply_noting(
        &self,
        mut settings: Settings,
        warnings: &mut Vec<String>,
    ) -> Result<Settings> {
        let flags = [
            ("--camera-yaw", "camera.yaw_deg", self.camera_yaw),
            ("--camera-pitch", "camera.pitch_deg", self.camera_pitch),
            ("--camera-distance", "camera.distance", self.camera_distance),
            ("--light-yaw", "light.yaw_deg", self.light_yaw),
            ("--light-pitch", "light.pitch_deg", self.light_pitch),
            ("--light-distance", "light.distance", self.light_distance),
        ];
        for (flag, key, value) in flags {
            let Some(value) = value else { continue };
            let clamped = settings.clamp(key, value);
            let c = &mut settings.camera;
            let l = &mut settings.light;
            let target = match key {
                "camera.yaw_deg" => &mut c.yaw_deg,
                "camera.pitch_deg" => &mut c.pitch_deg,
                "camera.distance" => &mut c.distance,
                "light.yaw_deg" => &mut l.yaw_deg,
                "light.pitch_deg" => &mut l.pitch_deg,
                _ => &mut l.distance,
            };
            *target = clamped.value;
            if let Some(warning) = clamped.warning {
                warnings.push(format!("warning: {flag} {value}: {warning}"));
            }
        }
        if let Some(envmap) = &self.envmap {
            settings.environment = envmap.clone();
        }
        if let Some(Size { width, height }) = self.size {
            settings.size = [width, height];
        }
        if let Some(path) = &self.model {
            settings.model = Some(path.clone());
        }
        if let Some(path) = &self.fragment_shader {
            settings.fragment_shader = Some(path.clone());
        }
        for assignment in &self.set {
            settings = settings_file::set_noting(&settings, assignment, warnings)?;
        }
        // Every value came in through a rule above; what is left is the model's.
        settings
            .validate()
            .map_err(|e| anyhow::anyhow!("the settings: {e}"))?;
        Ok(settings)
    }
}
