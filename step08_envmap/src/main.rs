fn main() -> std::process::ExitCode {
    common::run(step08_envmap::step())
}
