//! `handout grade DIR`: the exercise check (`common::exercise`) on a class's files, one
//! folder per student with files named by step (`alice/step05_specular.glsl`), as an
//! HTML table, students × steps: pass or fail, the mistake each looks like, a thumbnail
//! of its default view, and the file. A file that is missing, does not compile, or
//! runs past the time cap gets that in its cell; the rest of the class is still graded.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use anyhow::{bail, Context as _, Result};
use common::exercise::check::{References, CHECK_SIZE};
use common::exercise::child::Failure;
use common::exercise::{self, Outcome};
use common::headless::HeadlessContext;
use common::{Lab, Options, Step};

use crate::highlight::escape;

/// The table's file, in the output folder, with `thumbnails/` beside it.
pub const GRADE_HTML: &str = "grade.html";

/// One student's result for one step.
pub enum Cell {
    Pass {
        thumbnail: String,
    },
    Fail {
        thumbnail: String,
        looks_like: Option<(String, String)>,
        failed_views: usize,
        views: usize,
    },
    /// Missing, does not compile, timeout, or another failure: the words.
    Error(Failure),
}

pub struct Grades {
    pub students: Vec<String>,
    pub steps: Vec<Step>,
    /// `[student][step]`, with the file each cell is about.
    pub cells: Vec<Vec<(PathBuf, Cell)>>,
    pub cap: Duration,
}

/// The student folders in `dir`, sorted, and the steps any of them has a file for.
pub fn class(dir: &Path, all_steps: &[Step]) -> Result<(Vec<PathBuf>, Vec<Step>)> {
    let entries = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read the class folder {}", dir.display()))?;
    let mut students: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    students.sort();
    if students.is_empty() {
        bail!(
            "{} has no student folders: make one folder per student with files named by \
             step, e.g. {}/alice/step05_specular.glsl",
            dir.display(),
            dir.display()
        );
    }
    let steps: Vec<Step> = all_steps
        .iter()
        .filter(|step| {
            students
                .iter()
                .any(|s| s.join(format!("{}.glsl", step.name)).is_file())
        })
        .cloned()
        .collect();
    if steps.is_empty() {
        bail!(
            "no student folder in {} has a file named by a step (e.g. step05_specular.glsl)",
            dir.display()
        );
    }
    Ok((students, steps))
}

/// Grades the class in `dir` into `out`; `start` makes a render child for a step number.
pub fn grade(
    dir: &Path,
    out: &Path,
    all_steps: &[Step],
    start: &dyn Fn(usize, &Path, &Path) -> Command,
    cap: Duration,
) -> Result<Grades> {
    let (students, steps) = class(dir, all_steps)?;
    let thumbnails = out.join("thumbnails");
    std::fs::create_dir_all(&thumbnails)
        .with_context(|| format!("cannot make {}", thumbnails.display()))?;
    let context = HeadlessContext::new()?;
    let gl = &context.gl;
    let mut cells: Vec<Vec<(PathBuf, Cell)>> = students.iter().map(|_| Vec::new()).collect();
    for step in &steps {
        let number = all_steps
            .iter()
            .position(|s| s.name == step.name)
            .unwrap_or(0)
            + 1;
        let options = Options::with_size(CHECK_SIZE[0], CHECK_SIZE[1]);
        let mut lab = Lab::new(gl, step.clone(), &options)?;
        let references = References::new(gl, &mut lab)?;
        lab.delete(gl);
        let starter = |shader: &Path, folder: &Path| start(number, shader, folder);
        for (s, student) in students.iter().enumerate() {
            let file = student.join(format!("{}.glsl", step.name));
            let name = student.file_name().unwrap_or_default().to_string_lossy();
            let cell = match exercise::check_file(&references, &starter, &file, cap) {
                Outcome::Failed(failure) => Cell::Error(failure),
                Outcome::Checked(verdict, frames) => {
                    let thumbnail = format!("thumbnails/{name}-{}.png", step.name);
                    let small = image::imageops::thumbnail(
                        &frames[0],
                        CHECK_SIZE[0] / 2,
                        CHECK_SIZE[1] / 2,
                    );
                    common::files::save_image(&small, &out.join(&thumbnail))?;
                    if verdict.pass {
                        Cell::Pass { thumbnail }
                    } else {
                        Cell::Fail {
                            thumbnail,
                            looks_like: verdict
                                .looks_like
                                .map(|l| (l.candidate.title, l.candidate.section)),
                            failed_views: verdict.views.iter().filter(|v| !v.passes()).count(),
                            views: verdict.views.len(),
                        }
                    }
                }
            };
            println!("{name} {}: {}", step.name, cell_words(&cell));
            cells[s].push((file, cell));
        }
    }
    let grades = Grades {
        students: students
            .iter()
            .map(|s| {
                s.file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned()
            })
            .collect(),
        steps,
        cells,
        cap,
    };
    let html = document(&grades);
    common::files::write_atomic(&out.join(GRADE_HTML), html.as_bytes())?;
    Ok(grades)
}

/// A cell in a line, for the terminal.
pub fn cell_words(cell: &Cell) -> String {
    match cell {
        Cell::Pass { .. } => "pass".to_string(),
        Cell::Fail {
            looks_like: Some((title, section)),
            ..
        } => {
            format!("fail: looks like {title} (lab section {section})")
        }
        Cell::Fail {
            failed_views,
            views,
            ..
        } => format!("fail: {failed_views} of {views} views differ"),
        Cell::Error(failure) => match failure {
            Failure::Compile(log) => format!(
                "fail: does not compile: {}",
                log.lines().next().unwrap_or("")
            ),
            other => format!("fail: {other}"),
        },
    }
}

/// The HTML table.
pub fn document(grades: &Grades) -> String {
    let mut html = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>Shading Lab: grades</title><style>\
         body{font-family:sans-serif;margin:1em}table{border-collapse:collapse}\
         td,th{border:1px solid #999;padding:4px;vertical-align:top;font-size:12px;max-width:220px}\
         .pass{background:#dfd}.fail{background:#fdd}.file{color:#555;word-break:break-all}\
         pre{white-space:pre-wrap;word-break:break-all;font-size:11px}</style></head><body>\n\
         <h1>Shading Lab: grades</h1>\n",
    );
    let _ = writeln!(
        html,
        "<p>Each file is checked against its step's own shader: {}. Each render may take \
         {} s at most.</p>",
        escape(&exercise::tolerance()),
        grades.cap.as_secs()
    );
    html += "<table>\n<tr><th>student</th>";
    for step in &grades.steps {
        let _ = write!(html, "<th>{}</th>", escape(step.title));
    }
    html += "</tr>\n";
    for (student, row) in grades.students.iter().zip(&grades.cells) {
        let _ = write!(html, "<tr><th>{}</th>", escape(student));
        for (file, cell) in row {
            html += &cell_html(file, cell);
        }
        html += "</tr>\n";
    }
    html += "</table>\n</body></html>\n";
    html
}

fn cell_html(file: &Path, cell: &Cell) -> String {
    let file = format!(
        "<div class=\"file\">{}</div>",
        escape(&file.display().to_string())
    );
    let image = |thumbnail: &str| {
        format!(
            "<img src=\"{}\" alt=\"the default view\"><br>",
            escape(thumbnail)
        )
    };
    match cell {
        Cell::Pass { thumbnail } => format!(
            "<td class=\"pass\">{}<b>pass</b>{file}</td>",
            image(thumbnail)
        ),
        Cell::Fail {
            thumbnail,
            looks_like,
            failed_views,
            views,
        } => {
            let why = match looks_like {
                Some((title, section)) => format!(
                    "looks like {} (see the lab's section {})",
                    escape(title),
                    escape(section)
                ),
                None => format!("{failed_views} of {views} views differ"),
            };
            format!(
                "<td class=\"fail\">{}<b>fail</b>: {why}{file}</td>",
                image(thumbnail)
            )
        }
        Cell::Error(failure) => {
            let words = match failure {
                Failure::Missing(_) => "<b>missing</b>".to_string(),
                Failure::Compile(log) => {
                    format!("<b>fail</b>: does not compile<pre>{}</pre>", escape(log))
                }
                Failure::Timeout { view, cap, .. } => format!(
                    "<b>timeout</b>: view {} took over {} s (an endless loop?)",
                    escape(view),
                    cap.as_secs()
                ),
                Failure::Crashed(message) => format!(
                    "<b>fail</b>: the render failed<pre>{}</pre>",
                    escape(message)
                ),
            };
            format!("<td class=\"fail\">{words}{file}</td>")
        }
    }
}
