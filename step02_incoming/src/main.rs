fn main() -> std::process::ExitCode {
    common::run(step02_incoming::step())
}
