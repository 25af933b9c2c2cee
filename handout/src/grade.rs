//! `handout grade DIR`: the exercise check (`lab_check::exercise`) on a class's files, one
//! folder per student with files named by step (`alice/step05_specular.glsl`, or one or
//! two folders down: `ben/lab4/step05_specular.glsl`). It writes `grade.html` (students
//! × steps: pass, fail and the mistake, missing with the file of a near name, or why a
//! file has no picture; each cell linked to its report and heat maps; pass rates over
//! the students who handed a step in; every file not graded, with why) and `grade.csv`
//! for a gradebook. The rest of the class is graded whatever one file does; what fails
//! on the grader's side (a write, the temporary folder) ends the run with an error and
//! leaves the last complete grade in place (`output.rs`).

mod csv;
mod names;
mod output;
mod page;
mod report;
mod walk;
mod words;

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Result};
use common::{Options, Step};
use lab_check::exercise::check::{References, CHECK_SIZE};
use lab_check::exercise::child::Failure;
use lab_check::exercise::{self, Outcome};
use lab_render::headless::HeadlessContext;
use lab_render::Lab;

pub use csv::csv;
pub use names::{relation, student_order, Relation};
pub use page::document;
pub use report::utc_now;
pub use walk::{walk, Class, Handed, Link, StepFiles, Unused, MAX_DEPTH};
pub use words::{cell_words, compiler_message, hint, mistake, result};

/// The table's file, in the output folder, with `thumbnails/` and `reports/` beside it.
pub const GRADE_HTML: &str = "grade.html";

/// The gradebook's file, beside `grade.html`.
pub const GRADE_CSV: &str = "grade.csv";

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
    /// No file by the step's name; a file with a name near it, if any (under the
    /// student's folder).
    Missing {
        near: Option<PathBuf>,
    },
    /// The file is there but holds nothing (or only blanks).
    Empty,
    /// Does not compile, too slow, not a file, or another failure: the words.
    Error(Failure),
}

/// A cell with the files it is about, how long its check took and its report folder
/// (relative to the output folder).
pub struct Graded {
    /// The file checked, or where it was expected.
    pub file: PathBuf,
    /// The file as the page names it: `student/step05_specular.glsl`.
    pub shown: String,
    pub files: StepFiles,
    pub cell: Cell,
    /// None when nothing was checked (a missing or empty file).
    pub seconds: Option<f64>,
    pub report: Option<String>,
}

impl Graded {
    /// Whether the student handed the step in (a file by its name, empty or not).
    pub fn handed_in(&self) -> bool {
        !matches!(self.cell, Cell::Missing { .. })
    }

    pub fn passed(&self) -> bool {
        matches!(self.cell, Cell::Pass { .. })
    }

    /// Handed in and not passing.
    pub fn failing(&self) -> bool {
        self.handed_in() && !self.passed()
    }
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
    /// Every file under the class folder that was not graded, with why.
    pub not_graded: Vec<Unused>,
}

/// A name for a student's files that is safe in a file name and a URL, and distinct for
/// distinct folder names: letters, digits, `-` and `_` kept, any other byte as `~XX`.
pub fn slot(student: &std::ffi::OsStr) -> String {
    let mut slot = String::new();
    for &b in student.as_encoded_bytes() {
        if b.is_ascii_alphanumeric() || b == b'-' || b == b'_' {
            slot.push(b as char);
        } else {
            slot.push_str(&format!("~{b:02X}"));
        }
    }
    slot
}

/// A line of progress on stdout; a stdout that cannot be written (a full disk, a closed
/// pipe) ends the grade with an error rather than a panic, before the new grade replaces
/// the last one.
pub fn say(line: &str) -> Result<()> {
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "{line}")
        .and_then(|()| stdout.flush())
        .map_err(|e| {
            anyhow!(
                "cannot write the grade's progress to standard output: {e} (a full disk or a \
                 closed pipe?)"
            )
        })
}

/// Grades the class in `dir` into `out`; `start` makes a render child for a step number.
pub fn grade(
    dir: &Path,
    out: &Path,
    all_steps: &[Step],
    start: &dyn Fn(usize, &Path, &Path) -> Command,
    cap: Duration,
) -> Result<Grades> {
    output::install_handlers();
    let staging = output::Staging::new(out)?;
    let own = out.canonicalize().ok();
    let class = walk(dir, all_steps, own.as_deref())?;
    let context = HeadlessContext::new()?;
    let gl = &context.gl;
    let date = utc_now();
    let mut cells: Vec<Vec<Graded>> = class.students.iter().map(|_| Vec::new()).collect();
    for (column, step) in class.steps.iter().enumerate() {
        output::check_stop(out)?;
        let number = step.number() as usize;
        let options = Options::with_size(CHECK_SIZE[0], CHECK_SIZE[1]);
        let mut lab = Lab::new(gl, step.clone(), &options)?;
        let references = References::new(gl, &mut lab)?;
        let starter = |shader: &Path, folder: &Path| start(number, shader, folder);
        let check = Check {
            references: &references,
            lab: &lab,
            starter: &starter,
            cap,
            into: staging.path(),
            out,
        };
        for (s, student) in class.students.iter().enumerate() {
            output::check_stop(out)?;
            let files = student.steps[column].clone();
            let graded = check.one(student, step, files)?;
            let time = graded
                .seconds
                .map_or(String::new(), |s| format!(" ({s:.1} s)"));
            let mut from = String::new();
            if let Some(handed) = &graded.files.graded {
                if handed.relative.components().count() > 1 {
                    from += &format!(" [from {}]", graded.shown);
                }
                if let Some(link) = handed.link.as_ref().filter(|l| l.outside) {
                    from += &format!(
                        " [a link out of the class folder, to {}]",
                        link.target.display()
                    );
                }
            }
            say(&format!(
                "{} {}: {}{from}{time}",
                student.name,
                step.name,
                cell_words(&graded.cell)
            ))?;
            cells[s].push(graded);
        }
    }
    output::check_stop(out)?;
    let grades = Grades {
        students: class.students.iter().map(|s| s.name.clone()).collect(),
        steps: class.steps,
        cells,
        cap,
        renderer: context.renderer(),
        date,
        not_graded: class.unused,
    };
    if !grades.not_graded.is_empty() {
        say(&format!(
            "{} files not graded (listed on the page under \"Files not graded\"):",
            grades.not_graded.len()
        ))?;
        for file in &grades.not_graded {
            say(&format!("  not graded: {}: {}", file.file, file.reason))?;
        }
    }
    let write = |name: &str, text: String| {
        lab_scene::files::write_atomic(&staging.path().join(name), text.as_bytes())
    };
    write(GRADE_HTML, document(&grades))?;
    write(GRADE_CSV, csv(&grades))?;
    output::check_stop(out)?;
    staging.commit()?;
    Ok(grades)
}

/// What checking one file needs: the step's references, where the run writes.
struct Check<'a> {
    references: &'a References,
    lab: &'a Lab,
    starter: &'a dyn Fn(&Path, &Path) -> Command,
    cap: Duration,
    /// The run's own folder, moved into `out` at the end.
    into: &'a Path,
    out: &'a Path,
}

impl Check<'_> {
    fn one(&self, student: &walk::Student, step: &Step, files: StepFiles) -> Result<Graded> {
        let expected = student.folder.join(format!("{}.glsl", step.name));
        let Some(handed) = files.graded.clone() else {
            return Ok(Graded {
                shown: format!("{}/{}.glsl", student.name, step.name),
                file: expected,
                cell: Cell::Missing {
                    near: files.near.clone(),
                },
                files,
                seconds: None,
                report: None,
            });
        };
        let shown = format!("{}/{}", student.name, handed.relative.display());
        let file = handed.path.clone();
        let mut graded = Graded {
            file: file.clone(),
            shown,
            files,
            cell: Cell::Empty,
            seconds: None,
            report: None,
        };
        if is_empty(&file) {
            return Ok(graded);
        }
        let slot = format!(
            "{}-{}",
            slot(student.folder.file_name().unwrap_or_default()),
            step.name
        );
        let started = Instant::now();
        let outcome = exercise::check_file(self.references, self.starter, &file, self.cap);
        graded.seconds = Some(started.elapsed().as_secs_f64());
        // A render child ended by the signal is not the student's failure.
        output::check_stop(self.out)?;
        let report = format!("reports/{slot}");
        let (cell, report) = match outcome {
            Outcome::Failed(Failure::Missing(_)) => (Cell::Missing { near: None }, None),
            // The check could not write its frames (a full disk or quota): the grader's
            // fault, never the student's.
            Outcome::Failed(Failure::Unwritable(why)) => bail!(
                "cannot grade {}: the check could not write its frames ({why}), so the fault                  is on the grader's side, not the student's: fix that and grade again",
                graded.shown
            ),
            Outcome::Failed(failure) => {
                if let Failure::Crashed(why) = &failure {
                    self.blame(&graded.shown, step, why)?;
                }
                let text = format!("Check of {}: FAIL: {failure}\n", file.display());
                report::write_cell_report(&self.into.join(&report), self.references, &[], &text)?;
                (Cell::Error(failure), Some(report))
            }
            Outcome::Checked(mut verdict, frames) => {
                // The lab's model data stays after its GL objects went.
                exercise::explain(&mut verdict, self.references, self.lab);
                let thumbnail = format!("thumbnails/{slot}.png");
                let small =
                    image::imageops::thumbnail(&frames[0], CHECK_SIZE[0] / 2, CHECK_SIZE[1] / 2);
                lab_scene::files::save_image(&small, &self.into.join(&thumbnail))?;
                let text = exercise::table(self.references, &file, &verdict);
                let dir = self.into.join(&report);
                report::write_cell_report(&dir, self.references, &frames, &text)?;
                (words::cell_of(&verdict, thumbnail), Some(report))
            }
        };
        graded.cell = cell;
        graded.report = report;
        Ok(graded)
    }

    /// When a render fails for no reason the shader shows, renders the step's own
    /// shader the same way: when that fails too, the fault is the grader's (a full
    /// disk, the temporary folder, the driver), and the run ends with the message.
    fn blame(&self, shown: &str, step: &Step, why: &str) -> Result<()> {
        let answer = &step.fragment_shader;
        let outcome = exercise::check_file(self.references, self.starter, answer, self.cap);
        output::check_stop(self.out)?;
        if let Outcome::Failed(failure) = outcome {
            bail!(
                "cannot grade {shown}: the render failed ({why}), and the step's own shader \
                 {} fails the same way ({failure}), so the fault is on the grader's side, not \
                 the student's: fix that and grade again",
                answer.display()
            );
        }
        Ok(())
    }
}

/// An empty file, or one of only blanks: there is no shader to compile.
fn is_empty(path: &Path) -> bool {
    lab_scene::files::read(path, lab_scene::files::Kind::Shader)
        .is_ok_and(|bytes| bytes.iter().all(u8::is_ascii_whitespace))
}
