//! The trades' measurements: a frame with the picks, its error against the f64
//! reference and its cost (`--stats --trade`, the report's rows), and the window's
//! live Trade section. The trades themselves are `lab_scene::trade`.

pub mod error;
pub mod live;
pub mod measure;
pub mod table;
pub mod target;

pub use error::ImageError;
