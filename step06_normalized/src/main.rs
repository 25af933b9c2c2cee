fn main() -> std::process::ExitCode {
    common::run(step06_normalized::step())
}
