//! A cell's report page (the view table and its heat maps), and the run's date.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;
use lab_check::exercise::check::References;
use lab_check::exercise::{self, heatmap};

use super::page::href;
use crate::highlight::escape;

/// A cell's report folder: `report.txt` and the heat maps ([`exercise::write_report`]),
/// and `report.html` showing both; long lines (a compiler's message, a path) wrap.
pub fn write_cell_report(
    dir: &Path,
    references: &References,
    frames: &[image::RgbImage],
    text: &str,
) -> Result<()> {
    exercise::write_report(dir, references, frames, text)?;
    let mut html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width\"><title>Check report</title>\
         <style>body{{font-family:sans-serif;margin:1em}}\
         pre{{white-space:pre-wrap;overflow-wrap:anywhere}}\
         img{{width:384px;max-width:100%;margin:4px}}\
         figure{{display:inline-block;margin:0}}</style></head><body>\n\
         <p><a href=\"../../grade.html\">back to the grades</a></p><pre>{}</pre>\n",
        escape(text)
    );
    if !frames.is_empty() {
        let _ = writeln!(html, "<p>Heat maps: {}.</p>", escape(&heatmap::scale()));
    }
    for (i, view) in references.views.iter().enumerate().take(frames.len()) {
        let name = exercise::heat_map_name(i, &view.name);
        let _ = writeln!(
            html,
            "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
            href(&name),
            escape(&view.name),
            escape(&view.name)
        );
    }
    html += "</body></html>\n";
    lab_scene::files::write_atomic(&dir.join("report.html"), html.as_bytes())
}

/// Now, UTC, as `YYYY-MM-DD HH:MM`.
pub fn utc_now() -> String {
    let seconds = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, rest) = (seconds.div_euclid(86400), seconds.rem_euclid(86400));
    // Days since 1970-01-01 to a civil date (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + (month <= 2) as i64;
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}",
        rest / 3600,
        rest % 3600 / 60
    )
}
