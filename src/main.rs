fn main() -> std::process::ExitCode {
    rootray::cli::main()
}
