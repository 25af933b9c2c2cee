fn main() -> std::process::ExitCode {
    common::run(step07_fresnel::step())
}
