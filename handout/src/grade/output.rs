//! How a grade reaches its folder whole: every file of a run is written into a folder
//! of its own beside the old grade (`.grade-new-PID/`), and only at the end is the old
//! set (`grade.html`, `grade.csv`, `reports/`, `thumbnails/`) moved aside and the new
//! one moved in, the pages last. So a run that fails or is stopped (Ctrl-C, SIGTERM)
//! leaves the last complete grade as it was, never an old `grade.csv` beside new
//! reports; and a link at `grade.csv` is replaced, not followed. Signals only set a
//! flag (and stop the render child), which the grade reads between files.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;

use anyhow::{anyhow, bail, Context as _, Result};

use super::{GRADE_CSV, GRADE_HTML};

/// The folders of a grade, beside its pages.
pub const FOLDERS: [&str; 2] = ["reports", "thumbnails"];

const NEW: &str = ".grade-new-";
const OLD: &str = ".grade-old-";

static STOP: AtomicBool = AtomicBool::new(false);

/// Makes Ctrl-C and SIGTERM stop the grade between files, and a file over the size
/// limit (`ulimit -f`) a write error rather than the end of the process.
pub fn install_handlers() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        #[cfg(unix)]
        // SAFETY: setting a signal's disposition to "ignore" has no preconditions.
        unsafe {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
        }
        // Another handler set by the program that calls this keeps working; the grade
        // then only stops where that one ends the process.
        let _ = ctrlc::set_handler(|| {
            STOP.store(true, Ordering::SeqCst);
            stop_children();
        });
    });
}

/// An error when a signal asked the grade to stop.
pub fn check_stop(out: &Path) -> Result<()> {
    if STOP.load(Ordering::SeqCst) {
        bail!(
            "interrupted: the grade was stopped before it finished; {} still holds the last \
             complete grade, if there was one",
            out.display()
        );
    }
    Ok(())
}

/// Ends the render children (the only children the grade has), so that a signal sent
/// to the grade alone, not its whole process group, does not wait for a render to end.
fn stop_children() {
    #[cfg(target_os = "linux")]
    {
        let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
            return;
        };
        for task in tasks.filter_map(|t| t.ok()) {
            let children = std::fs::read_to_string(task.path().join("children"));
            for pid in children.iter().flat_map(|c| c.split_whitespace()) {
                if let Ok(pid) = pid.parse::<libc::pid_t>() {
                    // SAFETY: kill has no memory preconditions; a child not yet waited
                    // for keeps its pid, so this names no other process.
                    unsafe {
                        libc::kill(pid, libc::SIGKILL);
                    }
                }
            }
        }
    }
}

/// A run's own folder inside the output folder; removed unless it is committed.
pub struct Staging {
    out: PathBuf,
    new: PathBuf,
    committed: bool,
}

impl Staging {
    /// Makes `out` if need be and the run's folder in it, first removing what runs that
    /// were killed left there.
    pub fn new(out: &Path) -> Result<Staging> {
        lab_scene::files::make_folder(out, "the grade (--out)")?;
        remove_stale(out);
        // Refused when `out` holds a `reports/` of someone else's: a grade replaces its
        // own folders only.
        let ours = [GRADE_HTML, GRADE_CSV]
            .iter()
            .any(|f| std::fs::symlink_metadata(out.join(f)).is_ok());
        for folder in FOLDERS {
            if !ours && std::fs::symlink_metadata(out.join(folder)).is_ok() {
                bail!(
                    "{} has a {folder} that no grade wrote (there is no {GRADE_HTML} beside \
                     it): give --out a folder of its own, or an earlier grade's",
                    out.display()
                );
            }
        }
        let new = out.join(format!("{NEW}{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&new);
        std::fs::create_dir(&new)
            .with_context(|| format!("cannot make the folder {}", new.display()))?;
        for folder in FOLDERS {
            let path = new.join(folder);
            std::fs::create_dir(&path)
                .with_context(|| format!("cannot make the folder {}", path.display()))?;
        }
        Ok(Staging {
            out: out.to_path_buf(),
            new,
            committed: false,
        })
    }

    /// Where the run writes; the names inside are those of the output folder.
    pub fn path(&self) -> &Path {
        &self.new
    }

    /// Moves the old grade aside and the new one in, and removes the old. When a move
    /// fails, the old grade is put back and the new one removed.
    pub fn commit(mut self) -> Result<()> {
        let old = self.out.join(format!("{OLD}{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&old);
        std::fs::create_dir(&old)
            .with_context(|| format!("cannot make the folder {}", old.display()))?;
        // The pages go first and come back last: between the moves the folder holds
        // part of one grade, never pages of one beside reports of another.
        let names = [GRADE_HTML, GRADE_CSV, FOLDERS[0], FOLDERS[1]];
        let mut aside = Vec::new();
        let mut moved = Ok(());
        for name in names {
            let at = self.out.join(name);
            if std::fs::symlink_metadata(&at).is_err() {
                continue;
            }
            moved = std::fs::rename(&at, old.join(name))
                .with_context(|| format!("cannot move the old {} aside", at.display()));
            if moved.is_err() {
                break;
            }
            aside.push(name);
        }
        let mut placed = Vec::new();
        if moved.is_ok() {
            for name in names.iter().rev() {
                let to = self.out.join(name);
                moved = std::fs::rename(self.new.join(name), &to)
                    .with_context(|| format!("cannot write {}", to.display()));
                if moved.is_err() {
                    break;
                }
                placed.push(*name);
            }
        }
        if let Err(error) = moved {
            for name in placed {
                let _ = std::fs::rename(self.out.join(name), self.new.join(name));
            }
            for name in aside {
                let _ = std::fs::rename(old.join(name), self.out.join(name));
            }
            let _ = std::fs::remove_dir_all(&old);
            return Err(error);
        }
        self.committed = true;
        // The old grade's files (a link among them is removed, not what it names).
        let _ = std::fs::remove_dir_all(&old);
        std::fs::remove_dir(&self.new)
            .map_err(|e| anyhow!("cannot remove the folder {}: {e}", self.new.display()))
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.new);
        }
    }
}

/// Removes the run folders of grades whose process is gone (killed mid-run).
fn remove_stale(out: &Path) {
    let Ok(entries) = std::fs::read_dir(out) else {
        return;
    };
    for entry in entries.filter_map(|e| e.ok()) {
        let name = entry.file_name().to_string_lossy().into_owned();
        let pid = name.strip_prefix(NEW).or_else(|| name.strip_prefix(OLD));
        if let Some(pid) = pid.and_then(|p| p.parse::<u32>().ok()) {
            if !running(pid) {
                let _ = std::fs::remove_dir_all(entry.path());
            }
        }
    }
}

/// Whether process `pid` is running; where that cannot be told, it is taken as running.
fn running(pid: u32) -> bool {
    if pid == std::process::id() {
        return false;
    }
    let proc = Path::new("/proc");
    !proc.join("self").exists() || proc.join(pid.to_string()).exists()
}
