//! The lab's scene, without GL: the OBJ/MTL model and its checks, the settings and
//! settings files, the camera and light maths, the command line, the bundled assets,
//! the trades' names, what the lab tells a tool's watcher, and the one way the lab
//! reads and writes files.

pub mod assets;
pub mod camera;
pub mod cli;
pub mod clock;
pub mod files;
pub mod limits;
pub mod obj;
pub mod observe;
pub mod settings;
pub mod settings_file;
pub mod threads;
pub mod trade;
