//! `handout grade DIR`: the exercise check (`common::exercise`) on a class's files, one
//! folder per student with files named by step (`alice/step05_specular.glsl`). It writes
//! `grade.html` (students × steps: pass, fail and the mistake, missing with the file of
//! a near name, or why a file has no picture; each cell linked to its report and heat
//! maps; totals per student and step, mistakes by how many students made them) and
//! `grade.csv` for a gradebook. The rest of the class is graded whatever one file does.

mod page;

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use anyhow::{bail, Context as _, Result};
use common::exercise::check::{References, CHECK_SIZE};
use common::exercise::child::Failure;
use common::exercise::{self, Outcome};
use common::headless::HeadlessContext;
use common::{Lab, Options, Step};

pub use page::{csv, document, GRADE_CSV};

/// The table's file, in the output folder, with `thumbnails/` and `reports/` beside it.
pub const GRADE_HTML: &str = "grade.html";

/// One student's result for one step.
pub enum Cell {
    Pass {
        thumbnail: String,
    },
    Fail {
        thumbnail: String,
        /// The mistake's title and lab section, when one is named.
        looks_like: Option<(String, String)>,
        /// When none is: what differs.
        differs: Vec<String>,
        failed_views: usize,
        views: usize,
        /// Mean and largest code difference over the views.
        mean: f64,
        max: u8,
    },
    /// No file by the step's name; a file in the folder with a name near it, if any.
    Missing {
        near: Option<PathBuf>,
    },
    /// Does not compile, too slow, not a file, or another failure: the words.
    Error(Failure),
}

/// A cell with the file it is about, how long its check took and its report folder
/// (relative to the output folder).
pub struct Graded {
    pub file: PathBuf,
    pub cell: Cell,
    pub seconds: f64,
    pub report: Option<String>,
}

pub struct Grades {
    pub students: Vec<String>,
    pub steps: Vec<Step>,
    /// `[student][step]`.
    pub cells: Vec<Vec<Graded>>,
    pub cap: Duration,
    /// The GL renderer the class was rendered with.
    pub renderer: String,
    /// When the run started, UTC, `YYYY-MM-DD HH:MM`.
    pub date: String,
    /// Files in the student folders that no step names, even nearly (`carol/README.txt`).
    pub not_graded: Vec<String>,
}

/// The student folders in `dir`, sorted, and the steps any of them has a file for (or a
/// file with a near name).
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
        .enumerate()
        .filter(|(n, step)| {
            students.iter().any(|s| {
                s.join(format!("{}.glsl", step.name)).exists()
                    || near_name(s, step, n + 1).is_some()
            })
        })
        .map(|(_, step)| step.clone())
        .collect();
    if steps.is_empty() {
        bail!(
            "no student folder in {} has a file named by a step (e.g. step05_specular.glsl)",
            dir.display()
        );
    }
    Ok((students, steps))
}

/// A file in `folder` whose name is near step `number`'s file name but not it: another
/// case (`Step07_fresnel.glsl`), the number alone (`step5.glsl`, `05.glsl`), or a few
/// letters off (`step05_speculer.glsl`); never a file whose number is another step's.
pub fn near_name(folder: &Path, step: &Step, number: usize) -> Option<PathBuf> {
    let exact = format!("{}.glsl", step.name);
    let entries = std::fs::read_dir(folder).ok()?;
    let mut best: Option<(f64, PathBuf)> = None;
    for path in entries.filter_map(|e| e.ok().map(|e| e.path())) {
        let name = path
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .to_lowercase();
        if name == exact && path.file_name() == Some(OsStr::new(&exact)) {
            continue;
        }
        let stem = name.split('.').next().unwrap_or_default().to_string();
        let digits: String = stem.chars().filter(char::is_ascii_digit).collect();
        let letters: String = stem.chars().filter(char::is_ascii_alphabetic).collect();
        let rest = letters.strip_prefix("step").unwrap_or(&letters);
        let step_letters: String = step
            .name
            .chars()
            .filter(char::is_ascii_alphabetic)
            .collect();
        let same_number =
            digits.parse::<usize>().ok() == Some(number) && step_letters.contains(rest);
        // A number that is another step's rules the file out.
        let number_of_file = digits.parse::<usize>().ok();
        if number_of_file.is_some_and(|n| n != number) {
            continue;
        }
        let score = if name == exact {
            1.0
        } else if same_number {
            0.95
        } else if strsim::levenshtein(&stem, step.name) <= 2 {
            0.9
        } else {
            0.0
        };
        if score >= 0.9 && best.as_ref().is_none_or(|(b, _)| score > *b) {
            best = Some((score, path));
        }
    }
    best.map(|(_, path)| path)
}

/// The files of the student folders that are neither a step's file nor near a step's
/// name, as `student/file`: said on the page, so that nothing is skipped without a word.
pub fn not_graded(students: &[PathBuf], all_steps: &[Step]) -> Vec<String> {
    let mut files = Vec::new();
    for student in students {
        let Ok(entries) = std::fs::read_dir(student) else {
            continue;
        };
        let mut names: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        names.sort();
        for path in names.into_iter().filter(|p| p.is_file()) {
            let named = all_steps.iter().enumerate().any(|(n, step)| {
                path.file_name() == Some(OsStr::new(&format!("{}.glsl", step.name)))
                    || near_name(student, step, n + 1).as_deref() == Some(path.as_path())
            });
            if !named {
                let who = student.file_name().unwrap_or_default().to_string_lossy();
                let what = path.file_name().unwrap_or_default().to_string_lossy();
                files.push(format!("{who}/{what}"));
            }
        }
    }
    files
}

/// A name for a student's files that is safe in a file name and a URL, and distinct for
/// distinct folder names: letters, digits, `-` and `_` kept, any other byte as `~XX`.
pub fn slot(student: &OsStr) -> String {
    let bytes = student.as_encoded_bytes();
    let mut slot = String::new();
    for &b in bytes {
        if b.is_ascii_alphanumeric() || b == b'-' || b == b'_' {
            slot.push(b as char);
        } else {
            slot.push_str(&format!("~{b:02X}"));
        }
    }
    slot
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
    let date = page::utc_now();
    let mut cells: Vec<Vec<Graded>> = students.iter().map(|_| Vec::new()).collect();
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
            let name = student.file_name().unwrap_or_default();
            let slot = format!("{}-{}", slot(name), step.name);
            let started = Instant::now();
            let outcome = exercise::check_file(&references, &starter, &file, cap);
            let seconds = started.elapsed().as_secs_f64();
            let report = format!("reports/{slot}");
            let (cell, report) = match outcome {
                Outcome::Failed(Failure::Missing(_)) => (
                    Cell::Missing {
                        near: near_name(student, step, number),
                    },
                    None,
                ),
                Outcome::Failed(failure) => {
                    let text = format!("Check of {}: FAIL: {failure}\n", file.display());
                    page::write_cell_report(&out.join(&report), &references, &[], &text)?;
                    (Cell::Error(failure), Some(report))
                }
                Outcome::Checked(mut verdict, frames) => {
                    // The lab's model data stays after its GL objects went.
                    exercise::explain(&mut verdict, &references, &lab);
                    let thumbnail = format!("thumbnails/{slot}.png");
                    let small = image::imageops::thumbnail(
                        &frames[0],
                        CHECK_SIZE[0] / 2,
                        CHECK_SIZE[1] / 2,
                    );
                    common::files::save_image(&small, &out.join(&thumbnail))?;
                    let text = exercise::table(&references, &file, &verdict);
                    page::write_cell_report(&out.join(&report), &references, &frames, &text)?;
                    let cell = if verdict.pass {
                        Cell::Pass { thumbnail }
                    } else {
                        let differences = verdict.views.iter().map(|v| v.difference);
                        Cell::Fail {
                            thumbnail,
                            looks_like: (verdict.looks_like.as_ref())
                                .map(|l| (l.candidate.title.clone(), l.candidate.section.clone())),
                            differs: verdict.differs.clone(),
                            failed_views: verdict.views.iter().filter(|v| !v.passes()).count(),
                            views: verdict.views.len(),
                            mean: differences.clone().map(|d| d.mean).sum::<f64>()
                                / verdict.views.len().max(1) as f64,
                            max: differences.map(|d| d.max).max().unwrap_or(0),
                        }
                    };
                    (cell, Some(report))
                }
            };
            println!(
                "{} {}: {} ({seconds:.1} s)",
                name.to_string_lossy(),
                step.name,
                cell_words(&cell)
            );
            cells[s].push(Graded {
                file,
                cell,
                seconds,
                report,
            });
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
        renderer: context.renderer(),
        date,
        not_graded: not_graded(&students, all_steps),
    };
    for file in &grades.not_graded {
        eprintln!("not graded: {file} (no step's name, even nearly)");
    }
    common::files::write_atomic(&out.join(GRADE_HTML), document(&grades).as_bytes())?;
    common::files::write_atomic(&out.join(GRADE_CSV), csv(&grades).as_bytes())?;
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
        } => format!("fail: {failed_views} of {views} views differ, no known mistake matches"),
        Cell::Missing { near: Some(near) } => format!(
            "missing: did you mean {}?",
            near.file_name().unwrap_or_default().to_string_lossy()
        ),
        Cell::Missing { near: None } => "missing".to_string(),
        Cell::Error(failure) => match failure {
            Failure::Compile(log) => format!(
                "fail: does not compile: {}",
                log.lines().next().unwrap_or("")
            ),
            other => format!("fail: {other}"),
        },
    }
}
