//! Generates every committed asset under `common/scene/assets/`: the shader ball model and
//! its texture, the coarse and the textured sphere of the exercise check, and the
//! `None`, `Sky` and `Debug` cube maps.
//!
//! Run `cargo xtask gen-assets [OUTPUT_DIR]`. The output is
//! deterministic (same bytes every run), so regenerating only shows up in `git diff`
//! when this program changed. `common/scene/assets/README.md` is written by hand.

mod ball;
mod check_sphere;
mod coarse;
mod cubemaps;
mod font;
mod indent;
mod noise;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// The command line written into generated text files, so readers know where they come from.
pub const COMMAND: &str = "cargo xtask gen-assets";

#[derive(clap::Args)]
pub struct Arguments {
    /// Where to write them [default: common/scene/assets]
    output_dir: Option<PathBuf>,
}

/// `cargo xtask gen-assets [OUTPUT_DIR]`.
pub fn main(arguments: Arguments) -> Result<()> {
    let output = match arguments.output_dir {
        Some(dir) => dir,
        // The xtask crate sits beside common/ in the workspace.
        None => Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .context("the xtask crate has no parent folder")?
            .join("common/scene/assets"),
    };

    let models = output.join("models");
    create_dir(&models)?;
    let stats = ball::write_shader_ball(&models)?;
    for (material, triangles) in &stats.triangles_per_material {
        println!("  {material}: {triangles} triangles");
    }
    println!(
        "  bounding box: min {:?}, max {:?}",
        stats.bounds_min.to_array(),
        stats.bounds_max.to_array()
    );
    indent::write_indent_texture(&models.join("IndentC.png"))?;
    coarse::write_coarse_sphere(&models)?;
    check_sphere::write_check_sphere(&models)?;

    let envmaps = output.join("envmaps");
    for (name, write) in [
        ("None", cubemaps::write_none as fn(&Path) -> Result<()>),
        ("Sky", cubemaps::write_sky),
        ("Debug", cubemaps::write_debug),
    ] {
        let dir = envmaps.join(name);
        create_dir(&dir)?;
        write(&dir).with_context(|| format!("writing cube map {name}"))?;
    }

    println!("wrote assets to {}", output.display());
    Ok(())
}

fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))
}
