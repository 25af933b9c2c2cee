fn main() -> std::process::ExitCode {
    common::run(step09_emissive::step())
}
