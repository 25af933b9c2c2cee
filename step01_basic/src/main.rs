fn main() -> std::process::ExitCode {
    common::run(step01_basic::step())
}
