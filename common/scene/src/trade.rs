//! The lab's speed–accuracy trades, one implementation for the window, the command
//! line (`--trade NAME=VARIANT`) and `cargo xtask tradeoffs`: which trades there are,
//! which variant is the lab's, at which steps each applies, and how a pick is parsed.
//!
//! - [`shader`]: the variants that change the GLSL, as text added around the student's
//!   shader (their names and lines stay as they are);
//!
//! What a pick changes in a running lab is `lab_render::trade_state`; its cost and error
//! are measured by `lab_check::trade`.

use std::fmt;

pub mod shader;

/// The picks of the command line, set once before the lab is made.
pub static COMMAND_LINE: std::sync::OnceLock<Selection> = std::sync::OnceLock::new();

/// One trade: the choice the lab makes and the ones it could make instead.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Trade {
    Encoding,
    Fresnel,
    Normalization,
    Rate,
    Msaa,
    Filter,
    Sphere,
    Cubemap,
}

/// A variant of a trade: its name on the command line and what it does.
#[derive(Clone, Copy, Debug)]
pub struct Variant {
    pub name: &'static str,
    pub about: &'static str,
    /// `Err(why)` where this version of the lab cannot draw it.
    pub built: Result<(), &'static str>,
}

const fn built(name: &'static str, about: &'static str) -> Variant {
    Variant {
        name,
        about,
        built: Ok(()),
    }
}

const fn not_built(name: &'static str, about: &'static str, why: &'static str) -> Variant {
    Variant {
        name,
        about,
        built: Err(why),
    }
}

const NOT_YET: &str = "not built in the lab yet: only the lab's variant is drawn";

/// What the trade is, its variants (the lab's among them) and the steps it applies to.
pub struct Info {
    pub trade: Trade,
    pub name: &'static str,
    pub title: &'static str,
    pub variants: &'static [Variant],
    /// The lab's own variant's name.
    pub lab: &'static str,
    /// The first and the last step it applies to.
    pub steps: (usize, usize),
}

/// Every trade, in the order they are listed.
pub const TRADES: [Info; 8] = [
    Info {
        trade: Trade::Encoding,
        name: "encoding",
        title: "output encoding",
        variants: &[
            built(
                "srgb",
                "GL_FRAMEBUFFER_SRGB encodes into an sRGB framebuffer",
            ),
            built(
                "pow",
                "pow(c, 1/2.2) in the shader, into a linear framebuffer",
            ),
            built("none", "linear values go to the screen as they are"),
        ],
        lab: "srgb",
        steps: (1, 9),
    },
    Info {
        trade: Trade::Fresnel,
        name: "fresnel",
        title: "Fresnel reflectance",
        variants: &[
            built("schlick", "Schlick's approximation with r0 = Ks"),
            built(
                "schlick-ior",
                "Schlick's approximation with r0 from the index n = 1.5 (r0 = 0.04), \
                 times the specular map",
            ),
            built(
                "equations",
                "the Fresnel equations for a dielectric of index n = 1.5, times the \
                 specular map",
            ),
        ],
        lab: "schlick",
        steps: (7, 9),
    },
    Info {
        trade: Trade::Normalization,
        name: "normalization",
        title: "specular normalization",
        variants: &[
            built("none", "no factor: a tighter highlight reflects less light"),
            built("lab", "(s + 2) / 2"),
            built(
                "exact",
                "(s + 2)(s + 4) / (8 (2^(-s/2) + s)): Blinn-Phong's exact factor",
            ),
        ],
        lab: "lab",
        steps: (6, 9),
    },
    Info {
        trade: Trade::Rate,
        name: "rate",
        title: "shading rate",
        variants: &[
            built("pixel", "the fragment shader lights every pixel"),
            not_built(
                "vertex",
                "lit at the vertices, interpolated (Gouraud)",
                NOT_YET,
            ),
        ],
        lab: "pixel",
        steps: (2, 9),
    },
    Info {
        trade: Trade::Msaa,
        name: "msaa",
        title: "anti-aliasing",
        variants: &[
            built("1", "one sample a pixel"),
            built("2", "MSAA, 2 samples a pixel"),
            built("4", "MSAA, 4 samples a pixel"),
            built("8", "MSAA, 8 samples a pixel"),
        ],
        lab: "1",
        steps: (1, 9),
    },
    Info {
        trade: Trade::Filter,
        name: "filter",
        title: "texture filtering",
        variants: &[
            not_built("nearest", "the nearest texel of the base level", NOT_YET),
            not_built("bilinear", "four texels of the base level", NOT_YET),
            built("trilinear", "four texels of the two nearest mip levels"),
            not_built(
                "anisotropic",
                "many trilinear samples along the footprint",
                NOT_YET,
            ),
        ],
        lab: "trilinear",
        steps: (1, 9),
    },
    Info {
        trade: Trade::Sphere,
        name: "sphere",
        title: "light sphere's segments (sphere=SEGMENTS)",
        variants: &[built("16", "16 segments around, 8 from pole to pole")],
        lab: "16",
        steps: (1, 9),
    },
    Info {
        trade: Trade::Cubemap,
        name: "cubemap",
        title: "cube map's resolution (cubemap=SIZE)",
        variants: &[built(
            "full",
            "the cube map's faces as their files give them",
        )],
        lab: "full",
        steps: (8, 9),
    },
];

impl Trade {
    pub fn info(self) -> &'static Info {
        &TRADES[self as usize]
    }
}

impl Info {
    pub fn applies_to(&self, step: usize) -> bool {
        (self.steps.0..=self.steps.1).contains(&step)
    }

    pub fn variant(&self, name: &str) -> Option<&'static Variant> {
        self.variants.iter().find(|v| v.name == name)
    }

    fn steps_text(&self) -> String {
        match self.steps {
            (1, 9) => "every step".into(),
            (a, 9) => format!("steps {a} to 9"),
            (a, b) => format!("steps {a} to {b}"),
        }
    }

    fn names(&self) -> String {
        let names: Vec<&str> = self.variants.iter().map(|v| v.name).collect();
        names.join("|")
    }
}

/// The variants picked, one per trade at most; a trade not named is the lab's.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Selection {
    picks: Vec<(Trade, &'static str)>,
}

impl Selection {
    /// Parses the `--trade` values for `step`; `list` is not a pick (see [`list`]).
    pub fn parse(step: usize, values: &[String]) -> Result<Selection, String> {
        let mut selection = Selection::default();
        for value in values.iter().filter(|v| v.trim() != "list") {
            let (trade, variant) = parse_one(step, value)?;
            selection.set(trade, variant);
        }
        Ok(selection)
    }

    /// The variant in use for `trade`.
    pub fn get(&self, trade: Trade) -> &'static str {
        (self.picks.iter().find(|(t, _)| *t == trade))
            .map_or(trade.info().lab, |(_, variant)| variant)
    }

    /// Picks `variant` (one of the trade's names) for `trade`; the lab's removes the pick.
    pub fn set(&mut self, trade: Trade, variant: &'static str) {
        self.picks.retain(|(t, _)| *t != trade);
        if variant != trade.info().lab {
            self.picks.push((trade, variant));
            self.picks.sort();
        }
    }

    /// Whether every trade is the lab's.
    pub fn is_lab(&self) -> bool {
        self.picks.is_empty()
    }

    /// `encoding=pow msaa=4`, or `the lab's` when nothing is picked.
    pub fn describe(&self) -> String {
        if self.is_lab() {
            return "the lab's variants".into();
        }
        let picks: Vec<String> = (self.picks.iter())
            .map(|(t, v)| format!("{}={v}", t.info().name))
            .collect();
        picks.join(" ")
    }

    /// The MSAA sample count asked for (1 for none).
    pub fn samples(&self) -> i32 {
        self.get(Trade::Msaa).parse().unwrap_or(1)
    }
}

/// Reads `--trade`: `Ok(true)` for `--trade list` (print [`list`] and stop); else the
/// picks, which every lab made afterwards starts with. An unknown name or variant, or
/// one that does not apply to the step, is an error naming what is valid.
pub fn from_command_line(step: usize, values: &[String], headless: bool) -> anyhow::Result<bool> {
    if values.iter().any(|v| v.trim() == "list") {
        return Ok(true);
    }
    let selection = Selection::parse(step, values).map_err(anyhow::Error::msg)?;
    if !headless && selection.samples() > 1 {
        anyhow::bail!(
            "--trade msaa={}: the window does not draw MSAA yet; use it with --screenshot, \
             --stats or --probe",
            selection.samples()
        );
    }
    if !values.is_empty() {
        let _ = COMMAND_LINE.set(selection);
    }
    Ok(false)
}

fn parse_one(step: usize, value: &str) -> Result<(Trade, &'static str), String> {
    let all_names = || {
        let names: Vec<&str> = TRADES.iter().map(|t| t.name).collect();
        names.join(", ")
    };
    let Some((name, variant)) = value.split_once('=') else {
        return Err(format!(
            "--trade {value}: write NAME=VARIANT, e.g. --trade encoding=pow (the trades: \
             {}; --trade list shows them for this step)",
            all_names()
        ));
    };
    let (name, variant) = (name.trim(), variant.trim());
    let Some(info) = TRADES.iter().find(|t| t.name == name) else {
        return Err(format!(
            "--trade {value}: there is no trade `{name}`; the trades are {}",
            all_names()
        ));
    };
    let Some(found) = info.variant(variant) else {
        return Err(format!(
            "--trade {value}: `{variant}` is not a variant of {name}; write {name}={}",
            info.names()
        ));
    };
    if !info.applies_to(step) {
        return Err(format!(
            "--trade {value}: the {} trade applies to {}, not to step {step}",
            info.title,
            info.steps_text()
        ));
    }
    if let Err(why) = found.built {
        return Err(format!("--trade {value}: {name}={variant} is {why}"));
    }
    Ok((info.trade, found.name))
}

/// `--trade list`: the trades of `step`, a line per variant, the lab's marked.
pub fn list(step: usize) -> String {
    let mut text = format!("The trades of step {step} (--trade NAME=VARIANT):\n");
    for info in TRADES.iter().filter(|t| t.applies_to(step)) {
        text += &format!("{} ({}):\n", info.name, info.title);
        for variant in info.variants {
            let lab = if variant.name == info.lab {
                " (the lab's)"
            } else {
                ""
            };
            let why = variant
                .built
                .err()
                .map_or(String::new(), |w| format!(" [{w}]"));
            text += &format!(
                "  {}={}{lab}: {}{why}\n",
                info.name, variant.name, variant.about
            );
        }
    }
    text
}

/// Whether `--trade` was given: the window then opens with its Trade section open.
pub fn given_on_command_line() -> bool {
    COMMAND_LINE.get().is_some()
}

impl fmt::Display for Selection {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(&self.describe())
    }
}
