//! Shader hot reload. The folders of the two shader files are watched (so an editor that
//! writes a new file and renames it over the old one is seen too), with a once-a-second
//! look at the files as a fallback. A program that fails to build keeps the last good
//! one drawing; the same failing text is not tried again until it changes.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver};
use std::sync::Arc;
use std::time::{Duration, Instant, SystemTime};

use notify::event::{AccessKind, AccessMode, ModifyKind};
use notify::{EventKind, RecursiveMode, Watcher};

use crate::shader::{build_program, read_source, Program};

pub mod phases;

/// What a check found.
#[derive(Debug, PartialEq)]
pub enum Reload {
    /// A new program was built; the message is a one-line confirmation.
    Loaded(String),
    /// The changed text failed to build; the message has the log with file and line.
    Failed(String),
}

/// Called on the watcher's thread after each event that may be new text: lets a waiting
/// event loop wake.
pub type Wake = Arc<dyn Fn() + Send + Sync>;

pub struct ShaderReloader {
    pub vertex: PathBuf,
    pub fragment: PathBuf,
    /// The sources of the last build attempt, good or bad.
    last_sources: Option<(String, String)>,
    /// The error of the last attempt, shown in the UI until fixed.
    pub error: Option<String>,
    /// How many builds were tried (for the rule that a failing text is tried once).
    pub attempts: usize,
    /// The watcher, and a message from it for each event that may be new text.
    watcher: Option<(notify::RecommendedWatcher, Receiver<()>)>,
    wake: Option<Wake>,
    /// The last file that could not be read, so its message is given once.
    read_error: Option<String>,
    pending_failure: Option<String>,
    last_look: Instant,
    last_stamps: [Option<(SystemTime, u64)>; 2],
}

/// The fallback: without events, look at the files' times and sizes this often.
pub const POLL_INTERVAL: Duration = Duration::from_secs(1);

impl ShaderReloader {
    /// `current` is the source pair the running program was built from, if any.
    pub fn new(
        vertex: &Path,
        fragment: &Path,
        current: Option<(String, String)>,
    ) -> ShaderReloader {
        ShaderReloader {
            vertex: vertex.to_path_buf(),
            fragment: fragment.to_path_buf(),
            last_sources: current,
            error: None,
            attempts: 0,
            watcher: None,
            wake: None,
            read_error: None,
            pending_failure: None,
            last_look: Instant::now(),
            last_stamps: [stamp(vertex), stamp(fragment)],
        }
    }

    /// Starts watching the shader files' folders; without it only the fallback looks.
    pub fn watch(&mut self) {
        self.watch_and_wake(None);
    }

    /// The same, and `wake` is called after each event that may be new text (on the
    /// watcher's thread).
    pub fn watch_and_wake(&mut self, wake: Option<Wake>) {
        let (sender, events) = channel();
        self.wake = wake.clone();
        let names = [&self.vertex, &self.fragment].map(|p| p.file_name().map(|n| n.to_owned()));
        let ours = move |path: &PathBuf| names.iter().any(|n| path.file_name() == n.as_deref());
        let watcher = notify::recommended_watcher(move |event: notify::Result<notify::Event>| {
            let Ok(event) = event else { return };
            if event.paths.iter().any(&ours) && may_be_new_text(&event.kind) {
                phases::mark("seen");
                let _ = sender.send(());
                if let Some(wake) = &wake {
                    wake();
                }
            }
        });
        let Ok(mut watcher) = watcher else {
            eprintln!("warning: cannot watch shader files; looking for changes once a second");
            return;
        };
        let mut folders: Vec<&Path> = [&self.vertex, &self.fragment]
            .iter()
            .filter_map(|p| p.parent())
            .collect();
        folders.dedup();
        for folder in folders {
            if let Err(e) = watcher.watch(folder, RecursiveMode::NonRecursive) {
                eprintln!("warning: cannot watch {}: {e}", folder.display());
            }
        }
        self.watcher = Some((watcher, events));
    }

    pub fn is_watching(&self) -> bool {
        self.watcher.is_some()
    }

    /// What [`Self::watch_and_wake`] was given, for a reloader that takes this one's place.
    pub fn wake(&self) -> Option<Wake> {
        self.wake.clone()
    }

    /// Something may have changed: a watched event for our files, or the fallback's time.
    fn may_have_changed(&mut self) -> bool {
        let mut changed = false;
        if let Some((_, events)) = &self.watcher {
            changed |= events.try_iter().count() > 0;
        }
        if self.last_look.elapsed() >= POLL_INTERVAL {
            self.last_look = Instant::now();
            let stamps = [stamp(&self.vertex), stamp(&self.fragment)];
            changed |= stamps != self.last_stamps;
            self.last_stamps = stamps;
        }
        changed
    }

    /// Builds a new program if the files' text changed since the last attempt, and
    /// it replaces `program` once it also passes `accept` (which loads what it reads);
    /// a failure or a refusal is a failed reload, and `program` stays.
    pub fn rebuild_if_changed(
        &mut self,
        gl: &Arc<glow::Context>,
        program: &mut Program,
        accept: impl FnOnce(&Program) -> anyhow::Result<()>,
    ) -> Option<Reload> {
        if !self.may_have_changed() {
            return None;
        }
        self.reload_if_changed_with(gl, program, accept)
    }

    /// Forgets the sources of the last attempt, so the next look builds them again.
    pub fn forget_sources(&mut self) {
        self.last_sources = None;
    }

    /// Reads both files and builds them if their text differs from the last attempt.
    pub fn reload_if_changed(
        &mut self,
        gl: &Arc<glow::Context>,
        program: &mut Program,
    ) -> Option<Reload> {
        self.reload_if_changed_with(gl, program, |_| Ok(()))
    }

    /// [`Self::reload_if_changed`], with [`Self::rebuild_if_changed`]'s `accept`.
    pub fn reload_if_changed_with(
        &mut self,
        gl: &Arc<glow::Context>,
        program: &mut Program,
        accept: impl FnOnce(&Program) -> anyhow::Result<()>,
    ) -> Option<Reload> {
        let vertex = self.read(&self.vertex.clone());
        let fragment = self.read(&self.fragment.clone());
        let (Some(vertex), Some(fragment)) = (vertex, fragment) else {
            return self.take_read_failure();
        };
        if let Some(read_error) = self.read_error.take() {
            if self.error.as_ref() == Some(&read_error) {
                self.error = None; // readable again: the shown error is stale
            }
        }
        let sources = (vertex, fragment);
        if self.last_sources.as_ref() == Some(&sources) {
            return None;
        }
        self.attempts += 1;
        let result = build_program(gl, (&self.vertex, &sources.0), (&self.fragment, &sources.1))
            .and_then(|new_program| {
                // A program not accepted is deleted as it drops here.
                accept(&new_program)?;
                phases::mark("accepted");
                Ok(new_program)
            });
        self.last_sources = Some(sources);
        match result {
            Ok(new_program) => {
                *program = new_program;
                self.error = None;
                Some(Reload::Loaded(format!(
                    "Reloaded shader, ok! ({})",
                    self.fragment.display()
                )))
            }
            Err(e) => {
                let message = format!("{e:#}");
                self.error = Some(message.clone());
                Some(Reload::Failed(message))
            }
        }
    }
}

impl ShaderReloader {
    /// A shader's text, or `None` to wait: a file missing for a moment (an editor's
    /// rename) or empty (made and not yet written: building it would report a false
    /// "unexpected end of file") is tried again on the next event or look. A file that
    /// cannot be used (not UTF-8, too big, not a regular file) is reported once.
    fn read(&mut self, path: &Path) -> Option<String> {
        if !path.exists() {
            return None;
        }
        match read_source(path) {
            Ok(text) if text.is_empty() => None,
            Ok(text) => Some(text),
            Err(e) => {
                let message = format!("{e:#}");
                if self.read_error.as_ref() != Some(&message) {
                    self.read_error = Some(message.clone());
                    self.error = Some(message.clone());
                    self.pending_failure = Some(message);
                }
                None
            }
        }
    }

    /// A read failure found by [`Self::read`], to report as a failed reload.
    fn take_read_failure(&mut self) -> Option<Reload> {
        self.pending_failure.take().map(Reload::Failed)
    }
}

/// Whether a file event may mean new, whole text: a write that closed the file, a rename
/// onto it, a file made or removed. Not opens and reads (this reloader's own reads make
/// those, and a window woken by them would read again, and again), and on Linux not the
/// modifications of a save in place before its close: the first of them truncates the
/// file, and building then reports a half-written shader as broken. (Other systems have
/// no close event, so there a modification counts.)
fn may_be_new_text(kind: &EventKind) -> bool {
    match kind {
        EventKind::Access(AccessKind::Close(AccessMode::Write)) => true,
        EventKind::Access(_) | EventKind::Modify(ModifyKind::Metadata(_)) => false,
        EventKind::Modify(ModifyKind::Data(_)) => !cfg!(target_os = "linux"),
        _ => true,
    }
}

fn stamp(path: &Path) -> Option<(SystemTime, u64)> {
    let metadata = std::fs::metadata(path).ok()?;
    Some((metadata.modified().ok()?, metadata.len()))
}
