fn main() -> std::process::ExitCode {
    whereto::cli::main()
}
