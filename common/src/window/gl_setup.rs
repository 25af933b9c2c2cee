//! The GL side of opening the window: the driver settings asked for before the driver
//! loads, and the framebuffer config.

use glutin::config::{Config, GlConfig};

/// The environment variables [`prefer_quick_shader_compiles`] sets, and their values
/// (also `common::tools::QUICK_SHADER_COMPILES`, for the tests and the bench).
pub const QUICK_SHADER_COMPILES: [(&str, &str); 2] =
    [("GALLIVM_PERF", "nopt"), ("LP_NATIVE_VECTOR_WIDTH", "128")];

/// On Mesa's llvmpipe (no GPU), a saved shader waits for one LLVM compile of it. The
/// window is where shaders are edited, so it asks for the quicker compile (-O0, 128-bit
/// vectors): the compile takes about half as long, an edit shows about 40 % sooner,
/// and a frame costs about a fifth more, at the default size still inside a 60 Hz frame
/// (docs/performance.md).
/// Other drivers ignore both variables; one already set, even to "", is left as it is.
/// Runs before the driver is loaded, which reads them once.
pub fn prefer_quick_shader_compiles() {
    for (name, value) in QUICK_SHADER_COMPILES {
        if std::env::var_os(name).is_none() {
            std::env::set_var(name, value);
        }
    }
}

/// An sRGB-capable config, so `FRAMEBUFFER_SRGB` encodes exactly once.
pub fn pick_config(configs: Box<dyn Iterator<Item = Config> + '_>) -> Config {
    let configs: Vec<Config> = configs.collect();
    let srgb = configs
        .iter()
        .filter(|c| c.srgb_capable())
        .min_by_key(|c| c.num_samples()); // no MSAA: the lab has none
    match srgb {
        Some(config) => config.clone(),
        None => {
            eprintln!("warning: no sRGB-capable framebuffer; colours will look too dark");
            configs.into_iter().next().expect("at least one GL config")
        }
    }
}
