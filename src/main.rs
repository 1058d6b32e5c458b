//! The `whereto` binary (provisional entry point; the full CLI is assembled in `cli`).

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
