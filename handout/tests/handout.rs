//! The handout: all nine steps with real images and diffs, built from the files on disk
//! at run time, and an index.html that Chromium opens and draws without errors.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use common::Step;
use handout::diff::diff_steps;
use handout::source::StepSource;
use handout::{Config, Handout};
use lab_scene::cli::Size;
use tests::scratch_dir;

const WIDTH: u32 = 240;
const HEIGHT: u32 = 160;

/// One full handout (with close-ups and Markdown), made once for the tests that read it.
fn full_handout() -> &'static (PathBuf, Handout) {
    static HANDOUT: OnceLock<(PathBuf, Handout)> = OnceLock::new();
    HANDOUT.get_or_init(|| {
        let dir = scratch_dir("handout-full");
        let config = Config {
            out_dir: dir.clone(),
            size: Size {
                width: WIDTH,
                height: HEIGHT,
            },
            closeup: Some(Path::new(env!("CARGO_MANIFEST_DIR")).join("closeup.toml")),
            markdown: true,
            ..Config::new(&dir)
        };
        let handout = handout::generate(&all_steps::all_steps(), &config).expect("generate");
        (dir, handout)
    })
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn distinct_colours(image: &image::RgbImage) -> usize {
    image.pixels().map(|p| p.0).collect::<HashSet<_>>().len()
}

/// The `src="…"` of every image in the page.
fn image_links(html: &str) -> Vec<String> {
    html.split("<img src=\"")
        .skip(1)
        .map(|rest| rest[..rest.find('"').unwrap()].to_string())
        .collect()
}

#[test]
fn the_handout_has_all_nine_steps_with_images_and_diffs() {
    let (dir, handout) = full_handout();
    let html = read(&dir.join("index.html"));
    let steps = all_steps::all_steps();
    assert_eq!(handout.pages.len(), 9);
    for (index, step) in steps.iter().enumerate() {
        let page = &handout.pages[index];
        assert!(!page.source.summary.is_empty(), "{}: no summary", step.name);
        for needle in [
            format!("id=\"{}\"", step.name),
            format!("<h2>{}</h2>", step.title),
            handout::highlight::escape(&page.source.summary),
            format!("src=\"{}.png\"", step.name),
            format!("src=\"{}-closeup.png\"", step.name),
        ] {
            assert!(html.contains(&needle), "{}: no `{needle}`", step.name);
        }
        // Real renders: the right size, and not one flat colour.
        for file in [
            format!("{}.png", step.name),
            format!("{}-closeup.png", step.name),
        ] {
            let image = image::open(dir.join(&file)).expect(&file).to_rgb8();
            assert_eq!(image.dimensions(), (WIDTH, HEIGHT), "{file}");
            let colours = distinct_colours(&image);
            assert!(colours >= 100, "{file}: only {colours} distinct colours");
        }
        if index > 0 {
            let header = format!(
                "--- {}/shaders/fragment.glsl\n+++ {}/shaders/fragment.glsl",
                steps[index - 1].name,
                step.name
            );
            let diff = page.diff.as_ref().expect("a diff after the first step");
            assert!(diff.shader.unified.starts_with(&header), "{}", step.name);
            assert!(diff.shader.counts().0 > 0, "{}: adds no line", step.name);
            assert!(html.contains(&format!("+++ {}/shaders/fragment.glsl", step.name)));
        }
    }
    // The first step shows its whole shader; later ones only what changed.
    assert!(html.contains("The fragment shader: <code>step01_basic/shaders/fragment.glsl"));
    assert!(handout.pages[0].diff.is_none());
}

#[test]
fn the_rust_setup_diff_shows_only_where_a_step_adds_setup() {
    let (dir, handout) = full_handout();
    let html = read(&dir.join("index.html"));
    // The Rust setup diff only where a step adds setup code: the cube map (8) and the
    // emissive default (9).
    for (index, page) in handout.pages.iter().enumerate().skip(1) {
        let shown = html.contains(&format!("+++ {}/src/lib.rs", page.source.name));
        assert_eq!(
            shown,
            index >= 7,
            "{}: Rust diff shown: {shown}",
            page.source.name
        );
    }
    let rust_8 = &handout.pages[7].diff.as_ref().unwrap().rust.unified;
    assert!(rust_8.contains("\n+    frame.set_uniform(\"viewToWorldRotationTransform\""));
}

#[test]
fn each_step_lists_the_uniforms_its_shader_reads() {
    let (_, handout) = full_handout();
    // The uniforms each shader reads, with the ones a step adds marked.
    let names = |n: usize| -> Vec<&str> {
        let page = &handout.pages[n - 1];
        page.uniforms.iter().map(|u| u.name.as_str()).collect()
    };
    assert!(
        !names(1).contains(&"viewSpaceLightPosition"),
        "{:?}",
        names(1)
    );
    assert!(names(1).contains(&"diffuse_texture"));
    assert!(names(2).contains(&"viewSpaceLightPosition"));
    assert!(names(8).contains(&"environmentCubeTexture"));
    assert!(names(9).contains(&"material_emissive_color"));
    let new_in_8: Vec<&str> = (handout.pages[7].uniforms.iter())
        .filter(|u| u.new)
        .map(|u| u.name.as_str())
        .collect();
    assert_eq!(
        new_in_8,
        ["environmentCubeTexture", "viewToWorldRotationTransform"]
    );
}

#[test]
fn every_image_the_page_links_is_a_file_beside_it() {
    let (dir, handout) = full_handout();
    let html = read(&dir.join("index.html"));
    let links = image_links(&html);
    let figures: usize = (handout.pages.iter())
        .map(|p| p.figure_rows.iter().map(Vec::len).sum::<usize>())
        .sum();
    assert_eq!(figures, 26, "the lab's figures");
    assert_eq!(
        links.len(),
        9 + 18 + 8 + figures,
        "9 thumbnails, 18 images (the pixel ringed on the default view), 8 changes on \
         screen and the figures"
    );
    // Comparisons side by side: step 6's three exponents on one row.
    let rows: Vec<usize> = handout.pages[5].figure_rows.iter().map(Vec::len).collect();
    assert_eq!(rows, [3, 1], "step 6's figure rows");
    assert!(handout.pages[0].change.is_none() && handout.pages[8].change.is_some());
    for link in &links {
        assert!(dir.join(link).is_file(), "{link} is missing");
    }
}

#[test]
fn the_cover_lists_the_keys_once_before_the_first_step() {
    let (dir, _) = full_handout();
    let html = read(&dir.join("index.html"));
    let steps = all_steps::all_steps();
    // The cover has the window's mouse and keys, as --help and the panel list them:
    // once, before the first step.
    let keys = handout::keys::controls();
    let table = handout::keys::html_table(&keys);
    assert_eq!(html.matches(&table).count(), 1, "the cover's table of keys");
    let first_step = html.find(&format!("id=\"{}\"", steps[0].name)).unwrap();
    assert!(
        html.find(&table).unwrap() < first_step,
        "the keys after step 1"
    );
    assert!(
        table
            .contains("<tr><td><kbd>F12</kbd></td><td>screenshot, as the panel's button</td></tr>"),
        "{table}"
    );
}

#[test]
fn the_markdown_has_the_same_steps_images_diffs_and_keys() {
    let (dir, _) = full_handout();
    let steps = all_steps::all_steps();
    let keys = handout::keys::controls();
    // The Markdown has the same steps, images and diffs, and the README's table of keys.
    let markdown = read(&dir.join("handout.md"));
    let table = handout::keys::markdown_table(&keys);
    let at = markdown
        .find(&table)
        .expect("the table of keys in handout.md");
    assert!(
        at < markdown.find("\n## ").unwrap(),
        "the keys after a step"
    );
    assert_eq!(markdown.matches("\n## ").count(), 9);
    assert_eq!(markdown.matches("```diff\n").count(), 8 + 2);
    for step in &steps {
        assert!(markdown.contains(&format!("({}.png)", step.name)));
        assert!(markdown.contains(&format!("({}-closeup.png)", step.name)));
    }
}

/// Copies a step crate's shader and lib.rs into `dir`; returns the step pointing at them.
fn copy_step(step: &Step, dir: &Path) -> Step {
    let from = step.fragment_shader.parent().unwrap().parent().unwrap();
    let to = dir.join(step.name);
    for file in ["shaders/fragment.glsl", "src/lib.rs"] {
        std::fs::create_dir_all(to.join(file).parent().unwrap()).unwrap();
        std::fs::copy(from.join(file), to.join(file)).unwrap();
    }
    Step {
        fragment_shader: to.join("shaders/fragment.glsl"),
        ..step.clone()
    }
}

fn edit(path: &Path, edit: impl FnOnce(&str) -> String) {
    let text = read(path);
    let edited = edit(&text);
    assert_ne!(text, edited, "the edit changed nothing");
    std::fs::write(path, edited).unwrap();
}

#[test]
fn an_edited_shader_shows_in_the_diff_and_the_handout() {
    let dir = scratch_dir("handout-edit");
    let old = copy_step(&all_steps::step(4), &dir);
    let new = copy_step(&all_steps::step(5), &dir);
    let read_both = || {
        (
            StepSource::read(4, &old).unwrap(),
            StepSource::read(5, &new).unwrap(),
        )
    };
    let (before_old, before_new) = read_both();
    let before = diff_steps(&before_old, &before_new);
    assert!(!before.rust_setup_changes, "lib.rs differs only in names");

    let line = "    // Edited by the handout test: a < b & c.";
    edit(&new.fragment_shader, |text| {
        text.replacen("void main()\n{\n", &format!("void main()\n{{\n{line}\n"), 1)
    });
    edit(&dir.join("step05_specular/src/lib.rs"), |text| {
        format!("{text}\npub const EXTRA_SETUP: u32 = 1;\n")
    });

    let (after_old, after_new) = read_both();
    let after = diff_steps(&after_old, &after_new);
    assert!(after.shader.unified.contains(&format!("\n+{line}\n")));
    assert!(!before.shader.unified.contains(line));
    assert_eq!(after.shader.counts().0, before.shader.counts().0 + 1);
    assert!(after.rust_setup_changes, "a new line of setup code");

    // The terminal diff, plain and coloured.
    let plain = handout::terminal::format_diff(&after_old, &after_new, false);
    assert!(plain.contains(&format!("\n+{line}\n")), "{plain}");
    assert!(plain.contains("+pub const EXTRA_SETUP: u32 = 1;"));
    assert!(!plain.contains('\x1b'));
    let coloured = handout::terminal::format_diff(&after_old, &after_new, true);
    assert!(coloured.contains(&format!("\x1b[32m+{line}\x1b[0m")));

    // The handout's page, made from the same files (no render needed for the texts).
    let pages = handout::read_pages(&[old, new]).unwrap();
    let document = handout::html::document(&Handout::of_pages(
        pages,
        handout::Edition::Teacher,
        handout::Paper::A4,
    ));
    assert!(document.contains("Edited by the handout test: a &lt; b &amp; c."));
    assert!(document.contains("+++ step05_specular/src/lib.rs"));
}

/// Debian's `chromium`, or a Chromium or Chrome on PATH.
fn find_chromium() -> Option<PathBuf> {
    const NAMES: [&str; 4] = [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ];
    let on_path = std::env::var_os("PATH").into_iter().flat_map(|path| {
        std::env::split_paths(&path)
            .flat_map(|dir| NAMES.map(|name| dir.join(name)))
            .collect::<Vec<_>>()
    });
    std::iter::once(PathBuf::from("/usr/bin/chromium"))
        .chain(on_path)
        .find(|path| path.is_file())
}

/// Runs Chromium headless on the page; returns its stderr (the console log).
fn chromium(chromium: &Path, page: &Path, scratch: &Path, action: &str) -> String {
    let profile = scratch.join(format!("profile-{}", action.trim_start_matches('-')));
    let mut child = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1000,1400",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(action)
        .arg(format!("file://{}", page.display()))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start chromium");
    // Read stderr on a thread so a chatty Chromium cannot fill the pipe and stall.
    let mut stderr = child.stderr.take().unwrap();
    let log = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = std::io::Read::read_to_string(&mut stderr, &mut text);
        text
    });
    let deadline = Instant::now() + Duration::from_secs(120);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("chromium did not finish within 120 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let log = log.join().unwrap();
    assert!(status.success(), "chromium failed ({status}):\n{log}");
    log
}

#[test]
fn chromium_opens_the_handout_without_errors_and_draws_it() {
    let Some(chromium_path) = find_chromium() else {
        // The project's CI must run it; elsewhere, e.g. a course's machine, a browser is
        // optional.
        return tests::cannot_run(
            "chromium_opens_the_handout_without_errors_and_draws_it",
            "no Chromium or Chrome found (apt-get install chromium)",
        );
    };
    let (dir, _) = full_handout();
    let page = dir.canonicalize().unwrap().join("index.html");
    let scratch = scratch_dir("handout-chromium");
    let screenshot = scratch.join("screenshot.png");
    let log = chromium(
        &chromium_path,
        &page,
        &scratch,
        &format!("--screenshot={}", screenshot.display()),
    );
    // The page has no scripts: anything on its console (an error, an uncaught
    // exception) is a fault. Chromium logs console messages as `…:CONSOLE…`.
    let console: Vec<&str> = log
        .lines()
        .filter(|line| line.contains(":CONSOLE") || line.contains("Uncaught"))
        .collect();
    assert!(
        console.is_empty(),
        "console messages:\n{}",
        console.join("\n")
    );

    let image = image::open(&screenshot).expect("screenshot").to_rgb8();
    let colours = distinct_colours(&image);
    let white = image.pixels().filter(|p| p.0 == [255, 255, 255]).count();
    let non_white = 1.0 - white as f64 / (image.width() * image.height()) as f64;
    // The cover page shows the nine renders: many colours, much of it not white.
    assert!(colours > 500, "only {colours} distinct colours");
    assert!(non_white > 0.2, "{:.0}% not white", non_white * 100.0);

    // Printed, it is A4 pages: at least the cover and one per step.
    let pdf = scratch.join("handout.pdf");
    chromium(
        &chromium_path,
        &page,
        &scratch,
        &format!("--print-to-pdf={}", pdf.display()),
    );
    let bytes = std::fs::read(&pdf).expect("pdf");
    assert!(bytes.starts_with(b"%PDF"), "not a PDF");
    let pages = media_boxes(&bytes);
    assert!(pages.len() >= 10, "{} pages", pages.len());
    for [width, height] in pages {
        // A4 is 595 × 842 points.
        assert!((width - 595.0).abs() < 1.0 && (height - 842.0).abs() < 1.0);
    }
}

/// The width and height of each page of a PDF, from its `/MediaBox [0 0 w h]` entries.
fn media_boxes(pdf: &[u8]) -> Vec<[f64; 2]> {
    let text = String::from_utf8_lossy(pdf);
    text.split("/MediaBox [")
        .skip(1)
        .filter_map(|rest| {
            let numbers: Vec<f64> = rest[..rest.find(']')?]
                .split_whitespace()
                .filter_map(|n| n.parse().ok())
                .collect();
            match numbers[..] {
                [0.0, 0.0, width, height] => Some([width, height]),
                _ => None,
            }
        })
        .collect()
}

/// `handout diff` with this environment and these flags; its stdout. With `on_terminal`,
/// under `script`, which gives it a pseudo-terminal (`None` without `script`).
fn diff_output(env: &[(&str, &str)], flags: &[&str], on_terminal: bool) -> Option<String> {
    let binary = env!("CARGO_BIN_EXE_handout");
    let mut command = if on_terminal {
        let mut script = Command::new("script");
        let line = std::iter::once(binary)
            .chain(["diff", "4", "5"])
            .chain(flags.iter().copied())
            .collect::<Vec<_>>()
            .join(" ");
        script.args(["-qec", &line, "/dev/null"]);
        script
    } else {
        let mut direct = Command::new(binary);
        direct.args(["diff", "4", "5"]).args(flags);
        direct
    };
    for name in ["NO_COLOR", "CLICOLOR", "CLICOLOR_FORCE", "TERM"] {
        command.env_remove(name);
    }
    command.env("TERM", "xterm").envs(env.iter().copied());
    let output = command.stdin(Stdio::null()).output().ok()?;
    assert!(
        output.status.success(),
        "handout diff 4 5 {flags:?}: {}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    Some(String::from_utf8_lossy(&output.stdout).into_owned())
}

#[test]
fn handout_diff_colours_follow_the_flag_no_color_and_the_terminal() {
    let has_colour = |text: &str| text.contains("\x1b[32m+");
    let piped = diff_output(&[], &[], false).unwrap();
    assert!(piped.contains("diff -u"), "{piped:.200}");
    assert!(!piped.contains('\x1b'), "piped output is plain");
    assert!(has_colour(
        &diff_output(&[], &["--color", "always"], false).unwrap()
    ));
    let never = diff_output(&[("CLICOLOR_FORCE", "1")], &["--color", "never"], false).unwrap();
    assert!(!never.contains('\x1b'), "--color never is plain");

    let Some(terminal) = diff_output(&[], &[], true) else {
        return tests::cannot_run(
            "handout_diff_colours_follow_the_flag_no_color_and_the_terminal (its terminal \
             cases)",
            "no `script` to give it a terminal (apt-get install bsdutils)",
        );
    };
    assert!(
        has_colour(&terminal),
        "a terminal gets colour: {terminal:.200}"
    );
    let no_color = diff_output(&[("NO_COLOR", "1")], &[], true).unwrap();
    assert!(
        !no_color.contains('\x1b'),
        "NO_COLOR on a terminal is plain"
    );
    let forced = diff_output(&[("NO_COLOR", "1")], &["--color", "always"], true).unwrap();
    assert!(has_colour(&forced), "--color always wins over NO_COLOR");
}
