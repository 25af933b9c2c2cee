//! Moved: `cargo xtask tradeoffs`. This old command runs that.

#[path = "../moved_tool.rs"]
mod moved_tool;

fn main() -> std::process::ExitCode {
    moved_tool::forward("tradeoffs")
}
