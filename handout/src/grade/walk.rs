//! The class walk: every file under the class folder is either the one graded for a
//! student and step, or listed with the reason it is not. A step's file is found in
//! the student's folder or in a folder under it (`ben/lab4/step05_specular.glsl`, and
//! the page says where); links inside a student's folder are followed to files, never
//! to folders, and a link that leads out of the class folder is graded and said.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context as _, Result};
use common::Step;

use super::names::{relation, student_order, Relation};

/// How many folders down a student's files are looked for.
pub const MAX_DEPTH: usize = 4;

/// A file that is not graded, by its path under the class folder, and why not.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unused {
    pub file: String,
    pub reason: String,
}

/// Where a graded file leads, when it is a link.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Link {
    /// The file it finally names.
    pub target: PathBuf,
    /// Whether that is outside the class folder.
    pub outside: bool,
    /// The lab step whose own answer it is, if it is one.
    pub answer_of: Option<&'static str>,
}

/// The file graded for one student and step.
#[derive(Clone, Debug)]
pub struct Handed {
    pub path: PathBuf,
    /// Under the student's folder: `step05_specular.glsl` or `lab4/step05_specular.glsl`.
    pub relative: PathBuf,
    pub link: Option<Link>,
}

/// A student's files for one step: the one graded, or else the nearest name; and the
/// other files about the step (a backup, a copy in other capitals), as listed.
#[derive(Clone, Debug, Default)]
pub struct StepFiles {
    pub graded: Option<Handed>,
    pub near: Option<PathBuf>,
    pub others: Vec<PathBuf>,
}

pub struct Student {
    pub name: String,
    pub folder: PathBuf,
    /// One per step of the class, in the class's step order.
    pub steps: Vec<StepFiles>,
}

pub struct Class {
    pub students: Vec<Student>,
    /// The steps that some student has a file for, or a file with a near name.
    pub steps: Vec<Step>,
    /// Every other file under the class folder, in walk order.
    pub unused: Vec<Unused>,
}

/// One file (or link) under a student's folder.
struct Entry {
    relative: PathBuf,
    path: PathBuf,
}

/// Walks the class folder `dir`; `skip` is a folder not to look into (the grade's own
/// output, when it is inside the class folder).
pub fn walk(dir: &Path, all_steps: &[Step], skip: Option<&Path>) -> Result<Class> {
    let root = dir
        .canonicalize()
        .with_context(|| format!("cannot read the class folder {}", dir.display()))?;
    let mut unused = Vec::new();
    let folders = student_folders(dir, skip, &mut unused)?;
    let listed: Vec<(PathBuf, Vec<Entry>)> = (folders.into_iter())
        .map(|folder| {
            let entries = entries(&folder, &name_of(&folder), skip, &mut unused);
            (folder, entries)
        })
        .collect();
    let steps: Vec<(usize, &Step)> = (all_steps.iter().enumerate())
        .map(|(n, step)| (n + 1, step))
        .filter(|&(number, step)| {
            (listed.iter().flat_map(|(_, entries)| entries))
                .any(|e| related(e, step, number).is_some())
        })
        .collect();
    if steps.is_empty() {
        bail!(
            "no student folder in {} has a file named by a step (e.g. step05_specular.glsl)",
            dir.display()
        );
    }
    let mut grading = Grading {
        root: &root,
        all_steps,
        unused,
    };
    let students = (listed.into_iter())
        .map(|(folder, entries)| grading.student(folder, &entries, &steps))
        .collect();
    Ok(Class {
        students,
        steps: steps.into_iter().map(|(_, step)| step.clone()).collect(),
        unused: grading.unused,
    })
}

/// The folders at the top of the class folder, in the students' order; every other
/// entry there goes to `unused` with its reason. None is an error.
fn student_folders(
    dir: &Path,
    skip: Option<&Path>,
    unused: &mut Vec<Unused>,
) -> Result<Vec<PathBuf>> {
    let top = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read the class folder {}", dir.display()))?;
    let mut folders = Vec::new();
    let mut names: Vec<_> = top.filter_map(|e| e.ok()).collect();
    names.sort_by_key(|e| e.file_name());
    for entry in names {
        let path = entry.path();
        let shown = entry.file_name().to_string_lossy().into_owned();
        if is_skipped(&path, skip) {
            unused.push(said(&shown, "the grade's own output (--out)"));
        } else if shown.starts_with('.') {
            unused.push(said(&shown, "hidden: not looked into"));
        } else if path.is_dir() {
            folders.push(path);
        } else {
            unused.push(said(
                &shown,
                "not in a student's folder: each student's files go in a folder of their own",
            ));
        }
    }
    if folders.is_empty() {
        bail!(
            "{} has no student folders: make one folder per student with files named by \
             step, e.g. {}/alice/step05_specular.glsl",
            dir.display(),
            dir.display()
        );
    }
    folders.sort_by(|a, b| student_order(&name_of(a), &name_of(b)));
    Ok(folders)
}

/// How an entry's name relates to step `number`'s file name, if at all.
fn related(entry: &Entry, step: &Step, number: usize) -> Option<Relation> {
    relation(&name_of(&entry.relative), step.name, number)
}

/// Sorting each student's entries out among the steps, and what is left unused.
struct Grading<'a> {
    root: &'a Path,
    all_steps: &'a [Step],
    unused: Vec<Unused>,
}

impl Grading<'_> {
    /// A student's files for each of `steps`; an entry that no step names is unused.
    fn student(&mut self, folder: PathBuf, entries: &[Entry], steps: &[(usize, &Step)]) -> Student {
        let name = name_of(&folder);
        let mut used = vec![false; entries.len()];
        let per_step = (steps.iter())
            .map(|&(number, step)| self.step_files(&name, entries, &mut used, number, step))
            .collect();
        for (entry, used) in entries.iter().zip(used) {
            if !used {
                let shown = format!("{name}/{}", entry.relative.display());
                self.unused.push(said(
                    &shown,
                    "no step's name, even nearly (a step's file is named like \
                     step05_specular.glsl)",
                ));
            }
        }
        Student {
            name,
            folder,
            steps: per_step,
        }
    }

    /// The file graded for step `number` (the exact name, the shallowest first), or the
    /// nearest name; every other file about the step is unused, with why.
    fn step_files(
        &mut self,
        name: &str,
        entries: &[Entry],
        used: &mut [bool],
        number: usize,
        step: &Step,
    ) -> StepFiles {
        let mut about: Vec<(Relation, usize)> = (entries.iter().enumerate())
            .filter_map(|(i, e)| related(e, step, number).map(|r| (r, i)))
            .collect();
        // The exact name first, the shallowest first; then a `.glsl` before a
        // backup or a text copy, for "did you mean".
        about.sort_by_key(|&(r, i)| {
            let e = &entries[i];
            let glsl = e.relative.extension().is_some_and(|x| x == "glsl");
            (r, !glsl, e.relative.components().count(), i)
        });
        let mut files = StepFiles::default();
        let expected = format!("{}.glsl", step.name);
        for (rank, &(relation, i)) in about.iter().enumerate() {
            let entry = &entries[i];
            used[i] = true;
            let shown = format!("{name}/{}", entry.relative.display());
            if rank == 0 && relation == Relation::Exact {
                files.graded = Some(Handed {
                    path: entry.path.clone(),
                    relative: entry.relative.clone(),
                    link: link(&entry.path, self.root, self.all_steps),
                });
                continue;
            }
            let reason = match &files.graded {
                Some(graded) => format!(
                    "another file for {} ({}); the one graded is {}",
                    step.name,
                    same_text(&graded.path, &entry.path),
                    graded.relative.display()
                ),
                None if rank == 0 => {
                    files.near = Some(entry.relative.clone());
                    format!("its name is not {expected}: did you mean it? Rename it to {expected}")
                }
                None => format!("near {expected}, which this student does not have"),
            };
            if rank > 0 || files.graded.is_some() {
                files.others.push(entry.relative.clone());
            }
            self.unused.push(said(&shown, &reason));
        }
        files
    }
}

fn said(file: &str, reason: &str) -> Unused {
    Unused {
        file: file.to_string(),
        reason: reason.to_string(),
    }
}

fn name_of(path: &Path) -> String {
    path.file_name()
        .unwrap_or_default()
        .to_string_lossy()
        .into_owned()
}

fn is_skipped(path: &Path, skip: Option<&Path>) -> bool {
    skip.is_some_and(|skip| path.canonicalize().is_ok_and(|p| p == skip))
}

/// The files and file links under a student's folder (and folders named `*.glsl`); a
/// hidden or too deep folder or a link to a folder goes to `unused` with its reason.
fn entries(
    folder: &Path,
    student: &str,
    skip: Option<&Path>,
    unused: &mut Vec<Unused>,
) -> Vec<Entry> {
    let mut found = Vec::new();
    let mut walk = walkdir::WalkDir::new(folder)
        .min_depth(1)
        .max_depth(MAX_DEPTH + 1)
        .sort_by_file_name()
        .into_iter();
    while let Some(entry) = walk.next() {
        let entry = match entry {
            Ok(entry) => entry,
            Err(e) => {
                let at = e.path().and_then(|p| p.strip_prefix(folder).ok());
                let shown = at.map_or(student.to_string(), |at| {
                    format!("{student}/{}", at.display())
                });
                let why = e.io_error().map_or(e.to_string(), ToString::to_string);
                unused.push(said(&shown, &format!("cannot be read: {why}")));
                continue;
            }
        };
        let relative = entry.path().strip_prefix(folder).unwrap_or(entry.path());
        let shown = format!("{student}/{}", relative.display());
        let kind = entry.file_type();
        let hidden = name_of(relative).starts_with('.');
        if kind.is_dir() {
            // A folder by a step's file name is graded, and so said to be a folder.
            if name_of(relative).ends_with(".glsl") && entry.depth() <= MAX_DEPTH {
                found.push(Entry {
                    relative: relative.to_path_buf(),
                    path: entry.path().to_path_buf(),
                });
            }
            if is_skipped(entry.path(), skip) {
                unused.push(said(&shown, "the grade's own output (--out)"));
                walk.skip_current_dir();
            } else if hidden {
                unused.push(said(
                    &format!("{shown}/"),
                    "a hidden folder: not looked into",
                ));
                walk.skip_current_dir();
            } else if entry.depth() > MAX_DEPTH {
                unused.push(said(
                    &format!("{shown}/"),
                    &format!("more than {MAX_DEPTH} folders down: not looked into"),
                ));
            }
            continue;
        }
        if entry.depth() > MAX_DEPTH {
            continue;
        }
        if kind.is_symlink() && entry.path().is_dir() {
            unused.push(said(&shown, "a link to a folder: not followed"));
            continue;
        }
        // A file, a link to one or to nothing, a pipe: the check says what it is when a
        // step names it.
        found.push(Entry {
            relative: relative.to_path_buf(),
            path: entry.path().to_path_buf(),
        });
    }
    found
}

/// Where `path` leads, when it or a folder on its way is a link.
fn link(path: &Path, root: &Path, all_steps: &[Step]) -> Option<Link> {
    let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    let target = path.canonicalize().ok()?;
    if !is_link && target.starts_with(root) {
        return None;
    }
    let answer_of = (all_steps.iter())
        .find(|step| {
            step.fragment_shader
                .canonicalize()
                .is_ok_and(|a| a == target)
        })
        .map(|step| step.name);
    Some(Link {
        outside: !target.starts_with(root),
        target,
        answer_of,
    })
}

/// Whether two files hold the same text, in words.
fn same_text(a: &Path, b: &Path) -> &'static str {
    let read = |p: &Path| lab_scene::files::read(p, lab_scene::files::Kind::Shader).ok();
    match (read(a), read(b)) {
        (Some(x), Some(y)) if x == y => "the same text",
        (Some(_), Some(_)) => "a different text",
        _ => "not compared",
    }
}
