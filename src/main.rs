//! The `stow` command-line tool: everything happens in `stow::cli`.

fn main() -> std::process::ExitCode {
    stow::cli::main()
}
