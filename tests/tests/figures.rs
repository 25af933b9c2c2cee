//! The lab's figures (`stepNN_*/figures/`): every one loads, renders finite values, reads
//! only uniforms that are set, looks visibly different from its step's default view
//! (unless it says why not), matches its golden, and keeps its shader a few lines from
//! the step's own, so that `diff` shows the lab's point. Goldens: 240×160, tolerance as
//! in tests/tests/steps.rs; regenerate with `UPDATE_GOLDENS=1 cargo test -p tests --test
//! figures`.

use common::{Options, Step};
use lab_render::figures::{self, Figure};
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use tests::{all_steps, changed_lines, compare, goldens_dir, render_float, render_srgb, step};

const WIDTH: u32 = 240;
const HEIGHT: u32 = 160;

/// A figure shader may differ from its step's shader in at most this many lines (added
/// plus removed): its one-line intent comment and the lab's change.
const MAX_CHANGED_LINES: usize = 12;

fn figure_options(figure: &Figure) -> Options {
    Options {
        figure: Some(figure.name.clone()),
        ..Options::with_size(WIDTH, HEIGHT)
    }
}

fn every_figure() -> Vec<(Step, Figure)> {
    let mut all = Vec::new();
    for step in all_steps() {
        for figure in figures::list(&step).unwrap() {
            all.push((step.clone(), figure));
        }
    }
    all
}

#[test]
fn the_lab_text_figures_are_there() {
    let count = |n| figures::list(&step(n)).unwrap().len();
    // §2, §4, §5, §6, §7, §8, §9 and the sRGB appendix (in step 9).
    assert_eq!(
        [2, 4, 5, 6, 7, 8, 9].map(count),
        [2, 1, 3, 4, 3, 8, 5],
        "the figures listed in the lab text"
    );
    for (step, figure) in every_figure() {
        assert!(
            !figure.title.is_empty() && figure.caption.len() > 20,
            "{}",
            figure.name
        );
        if let Some(beside) = &figure.beside {
            figures::find(&step, beside)
                .unwrap_or_else(|e| panic!("{}: beside: {e:#}", figure.name));
        }
    }
}

#[test]
fn every_figure_shader_is_its_step_shader_with_a_small_change() {
    for (step, figure) in every_figure() {
        let Some(path) = figure
            .settings
            .get("fragment_shader")
            .and_then(|v| v.as_str())
        else {
            continue;
        };
        let shader = std::fs::read_to_string(path).unwrap();
        let own = std::fs::read_to_string(&step.fragment_shader).unwrap();
        let changed = changed_lines(&own, &shader);
        assert!(
            (1..=MAX_CHANGED_LINES).contains(&changed),
            "{} {}: {changed} lines differ from the step's shader (at most \
             {MAX_CHANGED_LINES}): copy the step's shader again and redo the figure's change",
            step.name,
            figure.name
        );
    }
}

#[test]
fn every_figure_renders_finite_values_with_every_uniform_it_reads_set() {
    let context = HeadlessContext::new().unwrap();
    for (step, figure) in every_figure() {
        let name = format!("{} {}", step.name, figure.name);
        let mut lab = Lab::new(&context.gl, step, &figure_options(&figure)).unwrap();
        let image = render_float(&context, &mut lab, WIDTH, HEIGHT).unwrap();
        assert_eq!(image.non_finite_count(), 0, "{name}: non-finite pixels");
        let warnings: Vec<&String> = lab
            .messages
            .iter()
            .filter(|m| m.contains("warning"))
            .collect();
        assert!(warnings.is_empty(), "{name}: {warnings:?}");
    }
}

#[test]
fn every_figure_differs_from_its_steps_default_view_and_matches_its_golden() {
    let context = HeadlessContext::new().unwrap();
    let update = tests::updating_goldens();
    let folder = goldens_dir().join("figures");
    std::fs::create_dir_all(&folder).unwrap();
    let mut failures = Vec::new();
    for step in all_steps() {
        let options = Options::with_size(WIDTH, HEIGHT);
        let mut lab = Lab::new(&context.gl, step.clone(), &options).unwrap();
        let default_view = render_srgb(&context, &mut lab, WIDTH, HEIGHT).unwrap();
        for figure in figures::list(&step).unwrap() {
            let name = format!("{}-{}", &step.name[..6], figure.name);
            let mut lab = Lab::new(&context.gl, step.clone(), &figure_options(&figure)).unwrap();
            let image = render_srgb(&context, &mut lab, WIDTH, HEIGHT).unwrap();
            let apart = compare(&image, &default_view).share_over(2);
            if figure.like_default.is_none() && apart <= 0.005 {
                failures.push(format!(
                    "{name}: only {:.2}% of pixels differ from the default view",
                    apart * 100.0
                ));
            }
            let golden_path = folder.join(format!("{name}.png"));
            if update {
                image.save(&golden_path).unwrap();
                continue;
            }
            let Ok(golden) = image::open(&golden_path) else {
                failures.push(format!("{name}: no golden (make it with UPDATE_GOLDENS=1)"));
                continue;
            };
            let difference = compare(&image, &golden.to_rgb8());
            if difference.mean > 0.5 || difference.outlier_share > 0.005 {
                let _ = image.save(std::env::temp_dir().join(format!("{name}.actual.png")));
                failures.push(format!("{name}: {difference:?}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn an_unknown_figure_is_an_error_that_lists_the_steps_figures() {
    let context = HeadlessContext::new().unwrap();
    let options = Options {
        figure: Some("incoming-intensity-closer".into()),
        ..Options::with_size(WIDTH, HEIGHT)
    };
    let error = Lab::new(&context.gl, step(2), &options).err().unwrap();
    let message = format!("{error:#}");
    assert!(
        message.contains("did you mean `incoming-intensity-close`")
            && message.contains("incoming-intensity, incoming-intensity-close"),
        "{message}"
    );
    let none = figures::find(&step(1), "anything").unwrap_err();
    assert!(format!("{none:#}").contains("has no figures"), "{none:#}");
    let listing = figures::describe(&step(8)).unwrap();
    assert_eq!(listing.lines().count(), 1 + 8, "{listing}");
    assert!(listing.contains("reflection-view-space"), "{listing}");
}

/// The panel's combo: a figure, then "none", gives back the default view exactly, and
/// flags given after a figure override it.
#[test]
fn choosing_a_figure_and_then_none_restores_the_default_view() {
    let context = HeadlessContext::new().unwrap();
    let options = Options::with_size(WIDTH, HEIGHT);
    let mut lab = Lab::new(&context.gl, step(8), &options).unwrap();
    let default_view = render_srgb(&context, &mut lab, WIDTH, HEIGHT).unwrap();
    let figure = figures::find(&step(8), "view-space-from-above").unwrap();
    lab.set_figure(&context.gl, Some(&figure)).unwrap();
    assert_eq!(lab.settings.camera.pitch_deg, -89.0);
    assert!(lab
        .fragment_shader()
        .ends_with("figures/reflection-view-space.glsl"));
    let shown = render_srgb(&context, &mut lab, WIDTH, HEIGHT).unwrap();
    let mut by_flag = Lab::new(&context.gl, step(8), &figure_options(&figure)).unwrap();
    assert_eq!(
        shown,
        render_srgb(&context, &mut by_flag, WIDTH, HEIGHT).unwrap()
    );
    lab.set_figure(&context.gl, None).unwrap();
    assert_eq!(lab.fragment_shader(), step(8).fragment_shader);
    assert_eq!(
        default_view,
        render_srgb(&context, &mut lab, WIDTH, HEIGHT).unwrap()
    );

    let overridden = Options {
        camera_pitch: Some(-10.0),
        set: vec!["light.distance=2".into()],
        ..figure_options(&figure)
    };
    let lab = Lab::new(&context.gl, step(8), &overridden).unwrap();
    assert_eq!(lab.settings.camera.pitch_deg, -10.0);
    assert_eq!(lab.settings.light.distance, 2.0);
    assert!(lab
        .fragment_shader()
        .ends_with("figures/reflection-view-space.glsl"));
}
