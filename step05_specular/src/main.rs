fn main() -> std::process::ExitCode {
    common::run(step05_specular::step())
}
