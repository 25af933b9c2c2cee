//! `handout --pdf`: the page printed by a Chromium or Chrome found on the machine,
//! headless, as a teacher would print it from the browser.

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{bail, Context as _, Result};

/// The names a Chromium or Chrome goes by on PATH, most likely first.
pub const BROWSERS: [&str; 6] = [
    "chromium",
    "chromium-browser",
    "google-chrome",
    "google-chrome-stable",
    "chrome",
    "microsoft-edge",
];

/// Where macOS keeps them, off PATH.
const MAC_BROWSERS: [&str; 2] = [
    "/Applications/Chromium.app/Contents/MacOS/Chromium",
    "/Applications/Google Chrome.app/Contents/MacOS/Google Chrome",
];

/// How long one print may take before it counts as stuck.
const PRINT_CAP: Duration = Duration::from_secs(180);

/// The first browser of [`BROWSERS`] on PATH (or in macOS's Applications).
pub fn find_browser() -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let dirs: Vec<PathBuf> = std::env::split_paths(&path).collect();
    BROWSERS
        .iter()
        .flat_map(|name| dirs.iter().map(move |dir| dir.join(name)))
        .chain(MAC_BROWSERS.iter().map(PathBuf::from))
        .find(|candidate| candidate.is_file())
}

/// The message when no browser is found: what to install.
pub fn no_browser_message() -> String {
    format!(
        "--pdf prints through Chromium or Chrome, and none was found on PATH (looked for {}). \
         Install one (Debian or Ubuntu: sudo apt-get install chromium; Fedora: sudo dnf \
         install chromium; macOS: Google Chrome), or open the HTML in a browser and print \
         it to PDF there",
        BROWSERS.join(", ")
    )
}

/// Prints `html` (a file) to `pdf` with `browser`; the PDF appears whole or not at all.
pub fn print(browser: &Path, html: &Path, pdf: &Path) -> Result<()> {
    let html = html
        .canonicalize()
        .with_context(|| format!("cannot find {}", html.display()))?;
    let folder = pdf.parent().unwrap_or(Path::new("."));
    let name = pdf.file_name().unwrap_or_default().to_string_lossy();
    let partial = folder.join(format!(".{name}.{}.part", std::process::id()));
    // A fresh profile each time: no first-run dialogs, no state left from a user's browser.
    static PRINTS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let profile = std::env::temp_dir().join(format!(
        "shading-lab-handout-chromium-{}-{nanos}-{}",
        std::process::id(),
        PRINTS.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    ));
    let result = run(browser, &html, &partial, &profile);
    let _ = std::fs::remove_dir_all(&profile);
    if let Err(error) = result {
        let _ = std::fs::remove_file(&partial);
        return Err(error);
    }
    std::fs::rename(&partial, pdf).with_context(|| format!("cannot write {}", pdf.display()))
}

fn run(browser: &Path, html: &Path, pdf: &Path, profile: &Path) -> Result<()> {
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-pdf-header-footer",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--print-to-pdf={}", pdf.display()))
        .arg(url(html))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot start {}", browser.display()))?;
    // Read stderr on a thread so a chatty browser cannot fill the pipe and stall.
    let mut stderr = child.stderr.take();
    let log = std::thread::spawn(move || {
        let mut text = String::new();
        if let Some(stderr) = stderr.as_mut() {
            let _ = stderr.read_to_string(&mut text);
        }
        text
    });
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break status;
        }
        if started.elapsed() > PRINT_CAP {
            let _ = child.kill();
            let _ = child.wait();
            bail!(
                "{} did not finish printing {} within {} s; try printing from the browser",
                browser.display(),
                html.display(),
                PRINT_CAP.as_secs()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let log = log.join().unwrap_or_default();
    let printed = std::fs::metadata(pdf).is_ok_and(|m| m.len() > 0);
    if !status.success() || !printed {
        let tail: Vec<&str> = log.lines().rev().take(8).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        bail!(
            "{} could not print {} ({status}); its last words:\n{}",
            browser.display(),
            html.display(),
            tail.join("\n")
        );
    }
    Ok(())
}

/// A `file://` URL of an absolute path, its unsafe characters escaped.
fn url(path: &Path) -> String {
    let mut url = String::from("file://");
    for byte in path.to_string_lossy().bytes() {
        match byte {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => {
                url.push(byte as char)
            }
            _ => url.push_str(&format!("%{byte:02X}")),
        }
    }
    url
}

/// The number of pages of a PDF, from its page objects (`/Type /Page`, not `/Pages`).
pub fn page_count(pdf: &[u8]) -> usize {
    let text = String::from_utf8_lossy(pdf);
    text.match_indices("/Type /Page")
        .filter(|(at, m)| !text[at + m.len()..].starts_with('s'))
        .count()
}

#[cfg(test)]
mod unit_tests {
    use super::*;

    #[test]
    fn a_path_with_spaces_becomes_a_file_url() {
        assert_eq!(
            url(Path::new("/tmp/my handout/index.html")),
            "file:///tmp/my%20handout/index.html"
        );
    }

    #[test]
    fn pages_are_counted_without_the_page_tree() {
        let pdf = b"<< /Type /Pages /Count 2 >> << /Type /Page >> << /Type /Page /MediaBox [] >>";
        assert_eq!(page_count(pdf), 2);
    }
}
