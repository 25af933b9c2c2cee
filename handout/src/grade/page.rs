//! The teacher's page, `grade.html`: the grid of students × steps across the page's
//! width (compact: a small thumbnail, a line or two of words, missing cells one word),
//! pass rates over the students who handed each step in, the mistakes by how many made
//! them, links out of the class folder, and every file not graded with why. A filter
//! (failing only; one step) works from the file itself: a few lines of script that read
//! and set the address's `#failing&step=NAME`.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use lab_check::exercise::{self, child::Failure};

use super::words::{hint, notes, NO_KNOWN_MISTAKE};
use super::{Cell, Graded, Grades, GRADE_CSV};
use crate::highlight::escape;

const STYLE: &str = "body{font-family:sans-serif;margin:1em}\
table{border-collapse:collapse}\
.grid{width:100%;table-layout:fixed}\
td,th{border:1px solid #999;padding:2px 4px;vertical-align:top;font-size:12px;\
text-align:left;overflow-wrap:anywhere}\
.grid thead th{position:sticky;top:0;background:#eee;z-index:1}\
.grid tbody th,.grid tfoot th{background:#eee}\
.thumb{float:left;height:40px;margin:0 4px 0 0}\
.pass{background:#cfc}.fail{background:#fcc}.error{background:#fdb}\
.missing{background:repeating-linear-gradient(45deg,#eee,#eee 6px,#ddd 6px,#ddd 12px);color:#555}\
.note,.time{color:#555;font-size:10px}.warn{color:#a00;font-weight:bold}\
details pre{white-space:pre-wrap;overflow-wrap:anywhere;font-size:10px;max-height:12em;\
overflow:auto;margin:2px 0}\
summary{cursor:pointer}\
.key span{padding:2px 6px;margin-right:6px;border:1px solid #999}\
.filters{background:#f4f4f4;padding:4px 8px;display:inline-block}";

/// The filter: reads `#failing&step=NAME`, hides the other columns and the rows
/// without a failing cell, and keeps the address in step with the controls.
const SCRIPT: &str = "(function(){\
var grid=document.getElementById('grid'),failing=document.getElementById('failing'),\
step=document.getElementById('step'),shown=document.getElementById('shown');\
function apply(){var parts=decodeURIComponent(location.hash.slice(1)).split('&'),only='';\
parts.forEach(function(p){if(p.indexOf('step=')===0)only=p.slice(5);});\
failing.checked=parts.indexOf('failing')>=0;step.value=only;if(step.value!==only)only='';\
grid.querySelectorAll('[data-step]').forEach(function(c){c.hidden=only!==''&&c.dataset.step!==only;});\
var rows=grid.querySelectorAll('tbody tr'),n=0;rows.forEach(function(r){\
var bad=r.querySelector('td.failing'+(only?'[data-step=\"'+only+'\"]':''))!==null;\
r.hidden=failing.checked&&!bad;if(!r.hidden)n++;});\
shown.textContent=n+' of '+rows.length+' students shown';}\
function set(){var p=[];if(failing.checked)p.push('failing');if(step.value)p.push('step='+step.value);\
location.hash=p.join('&');apply();}\
failing.addEventListener('change',set);step.addEventListener('change',set);\
window.addEventListener('hashchange',apply);apply();\
document.getElementById('filters').hidden=false;})();";

/// The HTML page.
pub fn document(grades: &Grades) -> String {
    let mut html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width\">\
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
             <span class=\"error\">no picture (empty, does not compile, too slow)</span>\
             <span class=\"missing\">missing</span></p>\n";
    html += "<p id=\"filters\" class=\"filters\" hidden><label><input type=\"checkbox\" \
             id=\"failing\"> failing only</label> · <label>step <select id=\"step\">\
             <option value=\"\">all</option>";
    for step in &grades.steps {
        let _ = write!(
            html,
            "<option value=\"{}\">{}</option>",
            step.name,
            escape(step.title)
        );
    }
    html += "</select></label> · <span id=\"shown\"></span></p>\n";
    html += &grid(grades);
    html += &mistakes_table(grades);
    html += &links_out(grades);
    html += &not_graded(grades);
    let _ = writeln!(html, "<script>{SCRIPT}</script>");
    html += "</body></html>\n";
    html
}

fn grid(grades: &Grades) -> String {
    let mut html =
        String::from("<table class=\"grid\" id=\"grid\">\n<colgroup><col style=\"width:10em\">");
    html += &"<col>".repeat(grades.steps.len());
    html += "<col style=\"width:6em\"></colgroup>\n<thead><tr><th>student</th>";
    for step in &grades.steps {
        let _ = write!(
            html,
            "<th data-step=\"{}\">{}</th>",
            step.name,
            escape(step.title)
        );
    }
    html += "<th>passed</th></tr></thead>\n<tbody>\n";
    for (student, row) in grades.students.iter().zip(&grades.cells) {
        let _ = write!(html, "<tr><th>{}</th>", escape(student));
        for (step, graded) in grades.steps.iter().zip(row) {
            html += &cell_html(step.name, graded);
        }
        let passed = row.iter().filter(|g| g.passed()).count();
        let _ = writeln!(html, "<td>{passed} of {}</td></tr>", row.len());
    }
    html += "</tbody>\n<tfoot><tr><th>passed, of those who handed it in</th>";
    for (s, step) in grades.steps.iter().enumerate() {
        let column = grades.cells.iter().map(|row| &row[s]);
        let handed = column.clone().filter(|g| g.handed_in()).count();
        let passed = column.filter(|g| g.passed()).count();
        let missing = grades.cells.len() - handed;
        let rate = match (passed * 100).checked_div(handed) {
            None => "no one handed it in".to_string(),
            Some(percent) => format!("{passed} of {handed} ({percent} %)"),
        };
        let missing = if missing == 0 {
            String::new()
        } else {
            format!("<div class=\"note\">{missing} missing</div>")
        };
        let _ = write!(html, "<td data-step=\"{}\">{rate}{missing}</td>", step.name);
    }
    html + "<td></td></tr></tfoot>\n</table>\n"
}

/// The mistakes named, by how many students made them.
fn mistakes_table(grades: &Grades) -> String {
    let mut by_mistake: BTreeMap<String, (String, Vec<&str>)> = BTreeMap::new();
    let mut unknown = 0;
    for (student, row) in grades.students.iter().zip(&grades.cells) {
        for graded in row {
            match &graded.cell {
                Cell::Fail {
                    looks_like: Some((title, section)),
                    ..
                } => {
                    let entry = by_mistake
                        .entry(title.clone())
                        .or_insert_with(|| (section.clone(), Vec::new()));
                    if !entry.1.contains(&student.as_str()) {
                        entry.1.push(student);
                    }
                }
                Cell::Fail { .. } => unknown += 1,
                _ => {}
            }
        }
    }
    let mut rows: Vec<_> = by_mistake.into_iter().collect();
    rows.sort_by(|a, b| b.1 .1.len().cmp(&a.1 .1.len()).then(a.0.cmp(&b.0)));
    let mut html = String::from("<h2>Mistakes by how many students made them</h2>\n");
    if unknown > 0 {
        let _ = writeln!(
            html,
            "<p>{unknown} failing pictures match {NO_KNOWN_MISTAKE}: their reports' heat maps \
             show where they differ.</p>"
        );
    }
    if rows.is_empty() {
        return html + "<p>No known mistake was named.</p>\n";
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

/// The graded files that are links out of the class folder.
fn links_out(grades: &Grades) -> String {
    let mut html = String::new();
    let out = (grades.cells.iter().flatten())
        .filter_map(|g| Some((g, g.files.graded.as_ref()?.link.as_ref()?)))
        .filter(|(_, link)| link.outside);
    for (graded, link) in out {
        let answer = link.answer_of.map_or(String::new(), |step| {
            format!(" <span class=\"warn\">the lab's own answer for {step}</span>")
        });
        let _ = write!(
            html,
            "<li><code>{}</code> → <code>{}</code>: {}{answer}</li>",
            escape(&graded.shown),
            escape(&link.target.display().to_string()),
            super::result(&graded.cell)
        );
    }
    if html.is_empty() {
        return html;
    }
    format!(
        "<h2>Links out of the class folder</h2>\n<p>These files are links to files outside \
         the class folder. They are graded as the file they lead to, which the student may \
         not have written:</p>\n<ul>{html}</ul>\n"
    )
}

fn not_graded(grades: &Grades) -> String {
    if grades.not_graded.is_empty() {
        return String::new();
    }
    let mut html = format!(
        "<h2>Files not graded</h2>\n<p>Every file in the class folder is graded or listed \
         here with the reason ({}):</p>\n<table><tr><th>file</th><th>why not graded</th></tr>\n",
        grades.not_graded.len()
    );
    for file in &grades.not_graded {
        let _ = writeln!(
            html,
            "<tr><td><code>{}</code></td><td>{}</td></tr>",
            escape(&file.file),
            escape(&file.reason)
        );
    }
    html + "</table>\n"
}

/// A relative link, percent-encoded where a URL needs it.
pub fn href(path: &str) -> String {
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

fn cell_html(step: &str, graded: &Graded) -> String {
    let report = graded.report.as_ref().map_or(String::new(), |r| {
        format!(" <a href=\"{}/report.html\">report</a>", href(r))
    });
    let time = graded.seconds.map_or(String::new(), |s| {
        format!(" <span class=\"time\">{s:.1} s</span>")
    });
    let mut notes_html = String::new();
    for note in notes(graded) {
        let class = if note.contains("outside the class folder") {
            "note warn"
        } else {
            "note"
        };
        let _ = write!(notes_html, "<div class=\"{class}\">{}</div>", escape(&note));
    }
    let image = |thumbnail: &str| {
        let src = href(thumbnail);
        match &graded.report {
            Some(r) => format!(
                "<a href=\"{}/report.html\"><img class=\"thumb\" src=\"{src}\" alt=\"the default view\"></a>",
                href(r)
            ),
            None => format!("<img class=\"thumb\" src=\"{src}\" alt=\"the default view\">"),
        }
    };
    let (class, words) = match &graded.cell {
        Cell::Pass { thumbnail } => ("pass", format!("{}<b>pass</b>", image(thumbnail))),
        Cell::Fail {
            thumbnail,
            looks_like,
            ..
        } => {
            let why = match looks_like {
                Some((title, section)) => format!(
                    "looks like {} <span class=\"note\">(the lab's section {})</span>",
                    escape(title),
                    escape(section)
                ),
                None => format!(
                    "<details><summary>{NO_KNOWN_MISTAKE}</summary>{}</details>",
                    escape(&hint(graded))
                ),
            };
            ("fail", format!("{}<b>fail</b>: {why}", image(thumbnail)))
        }
        Cell::Missing { near } => {
            let hint = near.as_ref().map_or(String::new(), |near| {
                let expected = graded.file.file_name().unwrap_or_default();
                format!(
                    ": did you mean <b>{}</b>? Rename it to {}",
                    escape(&near.display().to_string()),
                    escape(&expected.to_string_lossy())
                )
            });
            ("missing", format!("missing{hint}"))
        }
        Cell::Empty => (
            "error",
            "<b>empty file</b>: was the shader saved into it?".to_string(),
        ),
        Cell::Error(failure) => ("error", error_words(graded, failure)),
    };
    let failing = if graded.failing() { " failing" } else { "" };
    let title = escape(&graded.file.display().to_string());
    format!(
        "<td class=\"{class}{failing}\" data-step=\"{step}\" title=\"{title}\">{words}{report}{time}{notes_html}</td>"
    )
}

fn error_words(graded: &Graded, failure: &Failure) -> String {
    match failure {
        Failure::Compile(log) => {
            let first = log
                .lines()
                .find(|l| l.contains("error"))
                .or(log.lines().next());
            // The line without the path, `35:23: error: …`: the file is the cell's.
            let first = first.unwrap_or_default();
            let path = format!("{}:", graded.file.display());
            let short = first.strip_prefix(&path).unwrap_or(first);
            format!(
                "<details><summary><b>does not compile</b>: {}</summary><pre>{}</pre></details>",
                escape(short),
                escape(log)
            )
        }
        Failure::Timeout { view, cap, .. } => format!(
            "<b>too slow</b>: a runaway loop? view {} took over {:.1} s",
            escape(view),
            cap.as_secs_f64()
        ),
        other => format!(
            "<details><summary><b>no picture</b></summary><pre>{}</pre></details>",
            escape(&other.to_string())
        ),
    }
}
