//! Moved: `cargo xtask bench`. This old command runs that.

#[path = "../moved_tool.rs"]
mod moved_tool;

fn main() -> std::process::ExitCode {
    moved_tool::forward("bench")
}
