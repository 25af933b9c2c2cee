//! The teacher's page of `handout grade`: `grade.html`, `grade.csv`, and a report per
//! cell (the view table and its heat maps).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;
use common::exercise::check::References;
use common::exercise::child::Failure;
use common::exercise::{self, heatmap};

use super::{Cell, Graded, Grades};
use crate::highlight::escape;

/// The gradebook's file, beside `grade.html`.
pub const GRADE_CSV: &str = "grade.csv";

const STYLE: &str = "body{font-family:sans-serif;margin:1em}\
.scroll{overflow:auto;max-height:85vh;max-width:100%}\
table{border-collapse:collapse}\
td,th{border:1px solid #999;padding:3px;vertical-align:top;font-size:12px;max-width:128px}\
.grid thead th{position:sticky;top:0;background:#eee;z-index:1}\
.grid tbody th{position:sticky;left:0;background:#eee}\
.grid img{width:120px}\
.pass{background:#cfc}.fail{background:#fcc}.error{background:#fdb}\
.missing{background:repeating-linear-gradient(45deg,#eee,#eee 6px,#ddd 6px,#ddd 12px);color:#555}\
.file{color:#555;word-break:break-all;font-size:10px}\
pre{white-space:pre-wrap;word-break:break-all;font-size:10px;max-height:8em;overflow:auto}\
.key span{padding:2px 6px;margin-right:6px;border:1px solid #999}";

/// The HTML page.
pub fn document(grades: &Grades) -> String {
    let mut html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>Shading Lab: grades</title><style>{STYLE}</style></head><body>\n\
         <h1>Shading Lab: grades</h1>\n"
    );
    let _ = writeln!(
        html,
        "<p>Run {} UTC with Shading Lab {} on {}. Each file is checked against its step's own \
         shader: {}. Each view's render may take 25 times the step's own, at most {} s. \
         <a href=\"{GRADE_CSV}\">{GRADE_CSV}</a> has the same for a gradebook.</p>",
        escape(&grades.date),
        env!("CARGO_PKG_VERSION"),
        escape(&grades.renderer),
        escape(&exercise::tolerance()),
        grades.cap.as_secs()
    );
    html += "<p class=\"key\"><span class=\"pass\">pass</span><span class=\"fail\">fail</span>\
             <span class=\"error\">no picture (does not compile, too slow)</span>\
             <span class=\"missing\">missing</span></p>\n";
    html += "<div class=\"scroll\"><table class=\"grid\">\n<thead><tr><th>student</th>";
    for step in &grades.steps {
        let _ = write!(html, "<th>{}</th>", escape(step.title));
    }
    html += "<th>passed</th></tr></thead>\n<tbody>\n";
    for (student, row) in grades.students.iter().zip(&grades.cells) {
        let _ = write!(html, "<tr><th>{}</th>", escape(student));
        for graded in row {
            html += &cell_html(graded);
        }
        let passed = row
            .iter()
            .filter(|g| matches!(g.cell, Cell::Pass { .. }))
            .count();
        let _ = write!(html, "<td>{passed} of {}</td>", row.len());
        html += "</tr>\n";
    }
    html += "</tbody>\n<tfoot><tr><th>passed</th>";
    for s in 0..grades.steps.len() {
        let passed = (grades.cells.iter())
            .filter(|row| matches!(row[s].cell, Cell::Pass { .. }))
            .count();
        let total = grades.cells.len();
        let _ = write!(
            html,
            "<td>{passed} of {total} ({} %)</td>",
            passed * 100 / total.max(1)
        );
    }
    html += "<td></td></tr></tfoot>\n</table></div>\n";
    html += &mistakes_table(grades);
    if !grades.not_graded.is_empty() {
        html += "<h2>Files not graded</h2>\n<p>No step names these files, even nearly \
                 (a step's file is named like <code>step05_specular.glsl</code>):</p>\n<ul>";
        for file in &grades.not_graded {
            let _ = write!(html, "<li><code>{}</code></li>", escape(file));
        }
        html += "</ul>\n";
    }
    html += "</body></html>\n";
    html
}

/// The mistakes named, by how many students made them.
fn mistakes_table(grades: &Grades) -> String {
    let mut by_mistake: BTreeMap<String, (String, Vec<&str>)> = BTreeMap::new();
    for (student, row) in grades.students.iter().zip(&grades.cells) {
        for graded in row {
            if let Cell::Fail {
                looks_like: Some((title, section)),
                ..
            } = &graded.cell
            {
                let entry = by_mistake
                    .entry(title.clone())
                    .or_insert_with(|| (section.clone(), Vec::new()));
                if !entry.1.contains(&student.as_str()) {
                    entry.1.push(student);
                }
            }
        }
    }
    let mut rows: Vec<_> = by_mistake.into_iter().collect();
    rows.sort_by(|a, b| b.1 .1.len().cmp(&a.1 .1.len()).then(a.0.cmp(&b.0)));
    let mut html = String::from("<h2>Mistakes by how many students made them</h2>\n");
    if rows.is_empty() {
        html += "<p>No known mistake was named.</p>\n";
        return html;
    }
    html += "<table><tr><th>mistake</th><th>lab section</th><th>students</th><th>who</th></tr>\n";
    for (title, (section, students)) in rows {
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&title),
            escape(&section),
            students.len(),
            escape(&students.join(", "))
        );
    }
    html + "</table>\n"
}

/// A relative link, percent-encoded where a URL needs it.
fn href(path: &str) -> String {
    let mut url = String::new();
    for b in path.bytes() {
        if b.is_ascii_alphanumeric() || b"-_./~".contains(&b) {
            url.push(b as char);
        } else {
            let _ = write!(url, "%{b:02X}");
        }
    }
    url
}

fn cell_html(graded: &Graded) -> String {
    // The student's folder and the file name: the class folder is the same for all.
    let short: std::path::PathBuf = graded
        .file
        .iter()
        .rev()
        .take(2)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    let file = format!(
        "<div class=\"file\" title=\"{}\">{} · {:.1} s</div>",
        escape(&graded.file.display().to_string()),
        escape(&short.display().to_string()),
        graded.seconds
    );
    let report = graded.report.as_ref().map_or(String::new(), |r| {
        format!(" <a href=\"{}/report.html\">report</a>", href(r))
    });
    let image = |thumbnail: &str| {
        format!(
            "<img src=\"{}\" alt=\"the default view\"><br>",
            href(thumbnail)
        )
    };
    match &graded.cell {
        Cell::Pass { thumbnail } => format!(
            "<td class=\"pass\">{}<b>pass</b>{report}{file}</td>",
            image(thumbnail)
        ),
        Cell::Fail {
            thumbnail,
            looks_like,
            failed_views,
            views,
            ..
        } => {
            let why = match looks_like {
                Some((title, section)) => format!(
                    "looks like {} (see the lab's section {})",
                    escape(title),
                    escape(section)
                ),
                None => format!("{failed_views} of {views} views differ; no known mistake matches"),
            };
            format!(
                "<td class=\"fail\">{}<b>fail</b>: {why}{report}{file}</td>",
                image(thumbnail)
            )
        }
        Cell::Missing { near } => {
            let hint = near.as_ref().map_or(String::new(), |near| {
                format!(
                    ": did you mean <b>{}</b>? Rename it to {}",
                    escape(&near.file_name().unwrap_or_default().to_string_lossy()),
                    escape(
                        &graded
                            .file
                            .file_name()
                            .unwrap_or_default()
                            .to_string_lossy()
                    )
                )
            });
            format!("<td class=\"missing\"><b>missing</b>{hint}{file}</td>")
        }
        Cell::Error(failure) => {
            let words = match failure {
                Failure::Compile(log) => {
                    format!("<b>fail</b>: does not compile<pre>{}</pre>", escape(log))
                }
                Failure::Timeout { view, cap, .. } => format!(
                    "<b>too slow</b>: a runaway loop? view {} took over {:.1} s",
                    escape(view),
                    cap.as_secs_f64()
                ),
                other => format!("<b>fail</b>: <pre>{}</pre>", escape(&other.to_string())),
            };
            format!("<td class=\"error\">{words}{report}{file}</td>")
        }
    }
}

/// One CSV field, quoted when it must be.
fn field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// `grade.csv`: student, step, result, mistake, mean, max, seconds.
pub fn csv(grades: &Grades) -> String {
    let mut text = String::from("student,step,result,mistake,mean,max,seconds\n");
    for (student, row) in grades.students.iter().zip(&grades.cells) {
        for (step, graded) in grades.steps.iter().zip(row) {
            let (result, mistake, mean, max) = match &graded.cell {
                Cell::Pass { .. } => ("pass", String::new(), String::new(), String::new()),
                Cell::Fail {
                    looks_like,
                    mean,
                    max,
                    ..
                } => (
                    "fail",
                    looks_like.as_ref().map(|l| l.0.clone()).unwrap_or_default(),
                    format!("{mean:.3}"),
                    max.to_string(),
                ),
                Cell::Missing { .. } => ("missing", String::new(), String::new(), String::new()),
                Cell::Error(failure) => {
                    let result = match failure {
                        Failure::Compile(_) => "does not compile",
                        Failure::Timeout { .. } => "too slow",
                        _ => "no picture",
                    };
                    (result, String::new(), String::new(), String::new())
                }
            };
            let _ = writeln!(
                text,
                "{},{},{result},{},{mean},{max},{:.2}",
                field(student),
                step.name,
                field(&mistake),
                graded.seconds
            );
        }
    }
    text
}

/// A cell's report folder: `report.txt` and the heat maps ([`exercise::write_report`]),
/// and `report.html` showing both.
pub fn write_cell_report(
    dir: &Path,
    references: &References,
    frames: &[image::RgbImage],
    text: &str,
) -> Result<()> {
    exercise::write_report(dir, references, frames, text)?;
    let mut html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Check report</title>\
         <style>body{{font-family:sans-serif;margin:1em}}img{{width:384px;margin:4px}}\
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
    common::files::write_atomic(&dir.join("report.html"), html.as_bytes())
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
