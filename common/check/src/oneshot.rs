//! `--screenshot`, `--stats` and `--probe`: one frame drawn headless, its file or its
//! numbers printed, each part under the time limit.

use anyhow::Result;

use crate::watchdog;
use lab_render::headless::{
    non_finite_warning, render_frame, FrameStats, HeadlessContext, HeadlessWay, TargetFormat,
};
use lab_render::Step;
use lab_scene::cli::Options;
use lab_scene::files;

/// `--screenshot`, `--stats` and `--probe`: renders the step headless at the settings'
/// size, each part under the time limit.
pub fn run(step: Step, options: &Options) -> Result<()> {
    if let Some(path) = &options.screenshot {
        files::image_format(path)?; // before any work, and before any file is made
    }
    let limit =
        (options.time_limit).map_or(watchdog::DEFAULT_TIME_LIMIT, std::time::Duration::from_secs);
    let watchdog = watchdog::Watchdog::start(!limit.is_zero());
    watchdog.part("loading the scene and building the shader", limit);
    // The model, settings and cube map are read while the GL context is made.
    let preparing = lab_render::lab::Preparing::start(step, options);
    let context = HeadlessContext::new()?;
    let gl = &context.gl;
    let mut lab = preparing.finish(gl)?;
    // What loading found, before a render that may take long.
    lab.print_messages();
    let [width, height] = lab.settings.size;
    let draw = watchdog::draw_limit(limit, width, height);
    if let Some(path) = &options.screenshot {
        watchdog.part("drawing the frame", draw);
        let image = crate::trade::measure::screenshot(gl, &mut lab, [width, height])?;
        lab_render::marks::mark_first_frame();
        watchdog.pause();
        files::save_image(&image, path)?;
        drop(image);
        let way = match context.way() {
            HeadlessWay::EglDevice => String::new(),
            way => format!(", through {way}"),
        };
        files::print(format_args!(
            "wrote {} ({width}x{height}, {}{way})\n",
            path.display(),
            context.renderer()
        ))?;
        // NaN and infinite pixels are black in the PNG: say so, as `--stats` would.
        if !options.stats {
            watchdog.part("drawing the frame again to count its NaN pixels", draw);
            if let Some(warning) = non_finite_warning(gl, &mut lab, width, height)? {
                eprintln!("{warning}");
            }
        }
    }
    if options.stats {
        watchdog.part("drawing the frame for --stats", draw);
        let target = render_frame(gl, &mut lab, width, height, TargetFormat::Float32)?;
        lab_render::marks::mark_first_frame();
        let stats = FrameStats::of(&target.read_rgba32f(gl));
        watchdog.pause();
        files::print(format_args!("{stats}\n"))?;
        if !options.trade.is_empty() {
            watchdog.part(
                "measuring the trade's error and cost for --stats",
                draw * 40,
            );
            let text = crate::trade::measure::stats_text(gl, &mut lab, [width, height])?;
            watchdog.pause();
            files::print(text)?;
        }
    }
    if let Some(pixel) = options.probe {
        watchdog.part("drawing the frame for --probe", draw);
        let probed = crate::probe::probe(gl, &mut lab, pixel)?;
        watchdog.pause();
        files::print(probed)?;
    }
    lab.print_messages();
    Ok(())
}
