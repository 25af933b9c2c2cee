//! The lab's GL renderer: the shaders and their reload, textures and cube maps, the
//! model on the GPU, the light sphere, and [`Lab`] with its one render path
//! ([`Lab::render`]) that the window, `--screenshot`, the tests and the handout share;
//! the step's description ([`Step`], [`Frame`]) and the headless GL contexts.

pub mod figures;
pub mod gl_name;
pub mod gl_setup;
pub mod headless;
pub mod lab;
pub mod light_sphere;
pub mod marks;
pub mod model;
pub mod reload;
pub mod shader;
pub mod step;
pub mod texture;
pub mod trade_state;

pub use lab::Lab;
pub use step::{Frame, Step};
