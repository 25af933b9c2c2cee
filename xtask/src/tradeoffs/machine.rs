//! What the numbers were measured on: the machine, its load, the GL renderer, the date.

use std::process::Command;
use std::sync::Arc;

use common::glow::{self, HasContext};

pub struct Machine {
    pub uname: String,
    pub cpu: String,
    pub cores: usize,
    pub renderer: String,
    pub gl_version: String,
    pub date: String,
}

impl Machine {
    pub fn describe(gl: &Arc<glow::Context>) -> Machine {
        let command = |program: &str, args: &[&str]| {
            Command::new(program)
                .args(args)
                .output()
                .ok()
                .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
                .unwrap_or_else(|| "unknown".into())
        };
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|text| {
                text.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split_once(':'))
                    .map(|(_, name)| name.trim().to_string())
            })
            .unwrap_or_else(|| "unknown".into());
        // SAFETY: string queries on the current context.
        let (renderer, gl_version) = unsafe {
            (
                gl.get_parameter_string(glow::RENDERER),
                gl.get_parameter_string(glow::VERSION),
            )
        };
        Machine {
            uname: command("uname", &["-a"]),
            cpu,
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            renderer,
            gl_version,
            date: command("date", &["-u", "+%Y-%m-%d %H:%M UTC"]),
        }
    }
}

/// The 1, 5 and 15 minute load averages, as `uptime` shows them.
pub fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|text| {
            text.split_whitespace()
                .take(3)
                .collect::<Vec<_>>()
                .join(" ")
        })
        .unwrap_or_else(|_| "unknown".into())
}

/// The 1-minute load average.
pub fn load_one_minute() -> f64 {
    load_average()
        .split_whitespace()
        .next()
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}
