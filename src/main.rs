use std::process::ExitCode;

fn main() -> ExitCode {
    tiresweep::cli::install_signal_handler();
    match tiresweep::cli::run(std::env::args_os()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // Whatever a message quotes, no control byte reaches the
            // terminal.
            eprintln!(
                "error: {}",
                tiresweep::error::terminal_safe(&format!("{e:#}"))
            );
            ExitCode::FAILURE
        }
    }
}
