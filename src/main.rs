use std::process::ExitCode;

fn main() -> ExitCode {
    tiresweep::cli::install_signal_handler();
    match tiresweep::cli::run(std::env::args_os()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
