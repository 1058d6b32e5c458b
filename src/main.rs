//! The `whereto` binary: the command-line shell around the library.

mod cli;

fn main() -> std::process::ExitCode {
    // Behave like other Unix tools when the reader of our output goes away
    // (`whereto plan | head`): end quietly instead of panicking on a broken pipe.
    #[cfg(unix)]
    // SAFETY: called once at start-up, before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    cli::main()
}
