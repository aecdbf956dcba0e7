//! The command line's outputs: staged files committed into place and
//! listed, progress bars (on a terminal only, never with `--quiet`), and
//! text on stdout.

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

/// Renames every staged file into place and lists them on stderr unless
/// quiet.
pub fn commit(out: crate::io::Staged, quiet: bool) -> Result<()> {
    let written = out.commit()?;
    if !quiet {
        for w in written {
            eprintln!("wrote {}", w.display());
        }
    }
    Ok(())
}

/// A progress bar on stderr, hidden when quiet or when stderr is not a
/// terminal.
pub fn progress_bar(len: u64, msg: &str, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} bins ({eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(msg.to_string());
    bar
}

/// A spinner on stderr with a message and the elapsed time, for work of
/// unknown length (a fit, an identification); hidden with `--quiet` or
/// when stderr is not a terminal.
pub fn spinner(quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    bar
}

/// Writes `text` to standard output. A closed pipe (`| head -1`) is a
/// normal end, as for any Unix filter; any other failure (a full device) is
/// an error naming standard output.
pub fn print_stdout(text: &str) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(anyhow::Error::new(e).context("cannot write to standard output")),
    }
}
