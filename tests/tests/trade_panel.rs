//! One measurement of a trade everywhere. The window's Trade section measures what
//! `--stats --trade …` measures: the step's program opens in a window (under an Xvfb of
//! the test's own) with `--trade`, which opens the section; the error the panel prints
//! for the view on screen is compared with `--stats --trade …` run headless at the 3D
//! view's size. The step's trade table (`cargo xtask tradeoffs`, the handout) gives
//! the same numbers as `--stats --trade` too.

use std::process::Command;

use tests::display::{Display, Session};
use tests::scratch_dir;

/// The step program the student runs, any step (`SHADING_LAB_TEST_STEP`).
const LAB: &str = env!("CARGO_BIN_EXE_lab_step");

/// An error as both print it: `mean M, p99 P, max X codes, PSNR S dB (N pixels)`.
#[derive(Debug, PartialEq)]
struct Error {
    mean: f64,
    p99: f64,
    max: f64,
    psnr: f64,
    pixels: u64,
}

fn parse_error(line: &str) -> Error {
    let from = line
        .find("mean ")
        .unwrap_or_else(|| panic!("no error in {line:?}"));
    let number = |name: &str| -> f64 {
        let rest = &line[from..];
        let at = rest
            .find(name)
            .unwrap_or_else(|| panic!("no {name} in {line:?}"))
            + name.len();
        let digits: String = (rest[at..].chars())
            .take_while(|c| c.is_ascii_digit() || *c == '.')
            .collect();
        digits
            .parse()
            .unwrap_or_else(|_| panic!("{name} in {line:?}"))
    };
    Error {
        mean: number("mean "),
        p99: number("p99 "),
        max: number("max "),
        psnr: number("PSNR "),
        pixels: number("(") as u64,
    }
}

/// `--stats --trade …` headless at `size`: its line of the error against the reference.
fn stats_error(step: usize, size: &str, trades: &[&str]) -> Error {
    let mut command = Command::new(LAB);
    command
        .env("SHADING_LAB_TEST_STEP", step.to_string())
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .args(["--stats", "--size", size]);
    for trade in trades {
        command.args(["--trade", trade]);
    }
    let out = command.output().expect("the step's program starts");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{trades:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = (text.lines())
        .find(|l| l.starts_with("error against the f64 reference"))
        .unwrap_or_else(|| panic!("no error line in {text}"));
    parse_error(line)
}

/// The panel's line for `trades` at `step`, and the 3D view's size it was measured at.
fn panel_error(display: &Display, step: usize, trades: &[&str]) -> (Error, String) {
    let dir = scratch_dir(&format!("trade-panel-{step}-{}", trades.join("-")));
    let mut command = Command::new(LAB);
    command
        .env("SHADING_LAB_TEST_STEP", step.to_string())
        .env("DISPLAY", &display.name)
        .env_remove("WAYLAND_DISPLAY")
        .args(["--size", "760x480"]);
    for trade in trades {
        command.args(["--trade", trade]);
    }
    let s = Session::start(command, display, &dir);
    let line = s.output_line(|l| l.starts_with("trade panel: "));
    s.shot("panel");
    // `trade panel: encoding=pow at 360x480: error against …`
    let size = (line.split(" at ").nth(1))
        .and_then(|rest| rest.split(':').next())
        .unwrap_or_else(|| panic!("no size in {line:?}"))
        .to_string();
    (parse_error(&line), size)
}

fn assert_same(panel: &Error, stats: &Error, what: &str) {
    let close = |a: f64, b: f64| (a - b).abs() <= 0.05;
    assert!(
        close(panel.mean, stats.mean)
            && close(panel.p99, stats.p99)
            && close(panel.max, stats.max)
            && close(panel.psnr, stats.psnr)
            && panel.pixels == stats.pixels,
        "{what}: the panel says {panel:?}, --stats says {stats:?}"
    );
}

#[test]
fn the_panels_error_is_what_stats_says_for_the_same_view() {
    let Some(display) = Display::xvfb() else {
        return Display::skip_without();
    };
    for (step, trades) in [
        (9, &["encoding=pow"][..]),
        (6, &["normalization=exact", "encoding=none"][..]),
    ] {
        let (panel, size) = panel_error(&display, step, trades);
        let stats = stats_error(step, &size, trades);
        assert_same(
            &panel,
            &stats,
            &format!("step {step}, {trades:?} at {size}"),
        );
        assert!(
            panel.mean > 0.0,
            "a variant's error is not nothing: {panel:?}"
        );
    }
}

#[test]
fn the_trade_table_gives_what_stats_says_for_each_variant() {
    use common::Options;
    use lab_render::headless::HeadlessContext;
    use lab_render::Lab;
    let context = HeadlessContext::new().expect("headless GL");
    let gl = &context.gl;
    let options = Options::with_size(240, 160);
    let mut lab = Lab::new(gl, all_steps::step(7), &options).expect("step 7's lab");
    let mut progress = Vec::new();
    let rows =
        lab_check::trade::table::rows(gl, &mut lab, 3, |done, all| progress.push((done, all)))
            .expect("the table");
    let names: Vec<String> = (rows.iter())
        .map(|r| format!("{}={}", r.trade.info().name, r.variant))
        .collect();
    for wanted in [
        "encoding=none",
        "fresnel=equations",
        "normalization=exact",
        "msaa=4",
    ] {
        assert!(
            names.iter().any(|n| n == wanted),
            "no {wanted} in {names:?}"
        );
    }
    assert_eq!(progress.last(), Some(&(rows.len(), rows.len())));
    for name in ["encoding=pow", "fresnel=schlick-ior", "normalization=none"] {
        let row = &rows[names.iter().position(|n| n == name).unwrap()];
        let stats = stats_error(7, "240x160", &[name]);
        let table = Error {
            mean: (row.error.mean * 100.0).round() / 100.0,
            p99: row.error.p99,
            max: row.error.max,
            psnr: (row.error.psnr * 10.0).round() / 10.0,
            pixels: row.error.pixels as u64,
        };
        assert_same(&table, &stats, name);
    }
    let lab_rows: Vec<&String> = (rows.iter().zip(&names))
        .filter(|(r, _)| r.is_lab)
        .map(|(_, n)| n)
        .collect();
    assert_eq!(
        lab_rows,
        [
            "encoding=srgb",
            "fresnel=schlick",
            "normalization=lab",
            "msaa=1"
        ],
        "the lab's variants are marked"
    );
}
