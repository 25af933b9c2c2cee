fn main() -> std::process::ExitCode {
    common::run(step04_ambient::step())
}
