//! The `rotordyn` command-line tool: a thin layer over the `rotordyn` engine.

fn main() -> std::process::ExitCode {
    rotordyn_cli::main_entry()
}
