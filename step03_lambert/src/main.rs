fn main() -> std::process::ExitCode {
    common::run(step03_lambert::step())
}
