//! A Wayland compositor for the window tests: Weston's headless backend, started for
//! them in a runtime folder of its own, as `display` starts Xvfb for the X11 tests.
//!
//! Weston's headless backend has no seat (it lists no `wl_seat`: no pointer, no
//! keyboard), and Debian's Weston ships no test plugin to inject input, so a window
//! under it can be drawn and captured but not clicked or typed into.

use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// A running Weston: the socket's name and the folder it is in, for a client's
/// `WAYLAND_DISPLAY` and `XDG_RUNTIME_DIR`.
pub struct Weston {
    pub socket: String,
    pub runtime_dir: PathBuf,
    weston: Child,
}

const SOCKET: &str = "wayland-shading-lab";

impl Weston {
    /// Starts Weston's headless backend; `None`, with the reason printed, where Weston is
    /// not installed or does not start. CI must have it (.ci/run installs it).
    pub fn start() -> Option<Weston> {
        match Self::try_start() {
            Ok(weston) => Some(weston),
            Err(reason) => {
                assert!(
                    std::env::var_os("CI").is_none(),
                    "CI must run Weston (see .ci/run): {reason}"
                );
                eprintln!("skipped: {reason}");
                None
            }
        }
    }

    fn try_start() -> Result<Weston, String> {
        // A folder per Weston: its socket and lock file, and its log.
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let runtime_dir = std::env::temp_dir().join(format!(
            "shading-lab-weston-{}-{}",
            std::process::id(),
            COUNT.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&runtime_dir);
        std::fs::create_dir_all(&runtime_dir).map_err(|e| e.to_string())?;
        #[cfg(unix)]
        {
            // Wayland wants the runtime folder private to its user.
            use std::os::unix::fs::PermissionsExt;
            let private = std::fs::Permissions::from_mode(0o700);
            std::fs::set_permissions(&runtime_dir, private).map_err(|e| e.to_string())?;
        }
        let log = runtime_dir.join("weston.log");
        let log_file = std::fs::File::create(&log).map_err(|e| e.to_string())?;
        let weston = Command::new("weston")
            .args([
                "--backend=headless-backend.so",
                "--no-config",
                "--idle-time=0",
            ])
            .args(["--width=1280", "--height=800"])
            .arg(format!("--socket={SOCKET}"))
            .env("XDG_RUNTIME_DIR", &runtime_dir)
            .env_remove("WAYLAND_DISPLAY")
            .env_remove("DISPLAY")
            .stdin(Stdio::null())
            .stdout(log_file.try_clone().map_err(|e| e.to_string())?)
            .stderr(log_file)
            .spawn()
            .map_err(|e| format!("no Weston for the Wayland test ({e}; apt-get install weston)"))?;
        let mut weston = Weston {
            socket: SOCKET.to_string(),
            runtime_dir,
            weston,
        };
        // It is ready for clients once its socket is there.
        let end = Instant::now() + Duration::from_secs(20);
        while !weston.runtime_dir.join(SOCKET).exists() {
            let exited = weston.weston.try_wait().ok().flatten();
            if exited.is_some() || Instant::now() > end {
                let log = std::fs::read_to_string(&log).unwrap_or_default();
                return Err(format!("Weston did not start ({exited:?}):\n{log}"));
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        Ok(weston)
    }

    /// A command that runs as a Wayland client of this Weston, with no X display to
    /// fall back to.
    pub fn client(&self, program: impl AsRef<std::ffi::OsStr>) -> Command {
        let mut command = Command::new(program);
        command
            .env("XDG_RUNTIME_DIR", &self.runtime_dir)
            .env("WAYLAND_DISPLAY", &self.socket)
            .env_remove("WAYLAND_SOCKET")
            .env_remove("DISPLAY");
        command
    }
}

impl Drop for Weston {
    /// Ends Weston with SIGTERM, so that it closes its clients and removes its socket.
    fn drop(&mut self) {
        let _ = Command::new("kill")
            .arg(self.weston.id().to_string())
            .status();
        let _ = self.weston.wait();
        let _ = std::fs::remove_dir_all(&self.runtime_dir);
    }
}
