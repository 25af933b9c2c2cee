//! Course handouts and step diffs, made from the step crates' files as they are now.
//!
//! [`generate`] renders every step headless and writes `index.html` (and, if asked,
//! `handout.md`) with the PNGs beside it; [`terminal::print_diff`] is `handout diff A B`.
//! The texts come from disk at run time ([`source::StepSource::read`]), so an edited
//! shader is in the next handout without a rebuild.
//!
//! The modules in layers, each using only those below it: [`generate`] and [`grade`]
//! on top; [`html`] (the page: [`cover`], then each step's sheet from [`teacher`] or
//! [`student`]) and [`markdown`]; the sheets' shared parts ([`sheet`], [`trades`],
//! [`pixel`]'s table, [`code`]); the small [`pieces`] and [`layout`]; and at the bottom
//! the data ([`model`]), read from the steps' files ([`source`], [`diff`]).

pub mod code;
pub mod colour_map;
pub mod cover;
pub mod diff;
pub mod generate;
pub mod grade;
pub use lab_check::exercise::heatmap;
pub mod highlight;
pub mod html;
pub mod keys;
pub mod layout;
pub mod markdown;
pub mod model;
pub mod pdf;
pub mod pieces;
pub mod pixel_table;
pub mod pixel_terms;
pub mod render;
pub mod sheet;
pub mod source;
pub mod student;
pub mod teacher;
pub mod terminal;
pub mod trades;

pub use generate::{
    default_out_dir, generate, pdf_name, workspace_dir, Config, HANDOUT_MD, INDEX_HTML,
};
pub use layout::{Edition, Paper};
pub use model::{
    find_step, read_pages, shader_uniforms, FigureShot, Handout, Image, StepPage, TradeTable,
    Uniform, DEFAULT_SIZE,
};
