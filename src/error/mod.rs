//! Errors of the library. The command line adds file and path context with
//! `anyhow`.

mod gpu;

pub use gpu::GpuError;
use thiserror::Error;

/// An error raised by the library.
#[derive(Debug, Error)]
pub enum Error {
    /// A physical or numerical parameter is out of its domain.
    #[error("parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Dotted name, as in the parameter file (`plate.rho_h_kg_m2`).
        name: String,
        /// The offending value, as text.
        value: String,
        /// What the value must be.
        reason: String,
    },
    /// A problem too large for the memory of this machine.
    #[error("{what} needs {needed_bytes} bytes, more than the {limit_bytes} bytes allowed; reduce {hint}")]
    TooLarge {
        /// What would be allocated.
        what: String,
        /// Bytes it would take.
        needed_bytes: u128,
        /// Bytes allowed.
        limit_bytes: u128,
        /// Which parameter to reduce.
        hint: String,
    },
    /// Orders of a mode the model does not have (a measured mode that
    /// compares with nothing).
    #[error("{0}")]
    NoSuchMode(String),
    /// Modal identification found nothing it can stand behind (no stable
    /// pole, no resonance in the band), or data it cannot work on.
    #[error("identify: {0}")]
    Identification(String),
    /// The GPU backend failed or is missing.
    #[error("gpu: {0}")]
    Gpu(GpuError),
    /// The caller asked the work to stop ([`crate::cancel::request`]).
    #[error("interrupted")]
    Interrupted,
    /// An input file that cannot be read or does not hold what it must.
    #[error(
        "{path}{}{}: {reason}",
        .line.map(|l| format!(", line {l}")).unwrap_or_default(),
        .column.map(|c| format!(", column {c}")).unwrap_or_default()
    )]
    File {
        /// The file's name as the user gave it.
        path: String,
        /// 1-based line of the problem, when it has one.
        line: Option<usize>,
        /// 1-based column, where the reader knows it.
        column: Option<usize>,
        /// What is wrong, starting with the dataset where a file has several.
        reason: String,
    },
}

/// Result with the library's error.
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that `value` is finite and `> 0`.
pub fn positive(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, num(value), "must be a finite number > 0"))
    }
}

/// Checks that `value` is finite and `>= 0`.
pub fn non_negative(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(name, num(value), "must be a finite number >= 0"))
    }
}

/// Checks that `value` is finite.
pub fn finite(name: &str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(name, num(value), "must be a finite number"))
    }
}

/// An [`Error::File`]; the path and the reason pass through [`quote`]
/// (a reason may carry a cell of the file).
pub fn file(path: &str, line: Option<usize>, reason: impl Into<String>) -> Error {
    file_at(path, line, None, reason)
}

/// An [`Error::File`] at a line and column.
pub fn file_at(
    path: &str,
    line: Option<usize>,
    column: Option<usize>,
    reason: impl Into<String>,
) -> Error {
    Error::File {
        path: quote(path, MAX_QUOTED * 4),
        line,
        column,
        reason: quote(&reason.into(), MAX_QUOTED * 8),
    }
}

/// The most characters of one input value a message quotes.
pub const MAX_QUOTED: usize = 80;

/// Input as a message may show it on a terminal: control characters
/// written as escapes (`\x1b`, `\n`, `\u{9b}`), so that no byte of a file
/// or an argument can move the cursor or clear the screen, and text longer
/// than `max_chars` cut, with its length stated. Every message that quotes
/// a user's value goes through here.
pub fn quote(s: &str, max_chars: usize) -> String {
    let mut out = String::new();
    let mut n = 0usize;
    for c in s.chars() {
        n += 1;
        if n > max_chars {
            continue;
        }
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x80 && c.is_control() => {
                out.push_str(&format!("\\x{:02x}", c as u32));
            }
            c if c.is_control() => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    if n > max_chars {
        out.push_str(&format!("... ({n} characters)"));
    }
    out
}

/// A whole message as the terminal gets it: every control character but
/// the newline escaped as [`quote`] does, nothing cut.
pub fn terminal_safe(s: &str) -> String {
    short_numbers(s)
        .split('\n')
        .map(|l| quote(l, usize::MAX))
        .collect::<Vec<_>>()
        .join("\n")
}

/// `text` with each number written out in more than 20 digits (as `{}`
/// writes an f64 of 1e81 or 1e-81) rewritten as [`num`] writes it, in
/// exponent notation: every value in a message reads as the user would
/// write it.
pub fn short_numbers(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut run = String::new();
    let flush = |run: &mut String, out: &mut String| {
        let long = run.chars().filter(char::is_ascii_digit).count() > 20;
        match run.parse::<f64>() {
            Ok(x) if long && run.matches('.').count() <= 1 => out.push_str(&num(x)),
            _ => out.push_str(run),
        }
        run.clear();
    };
    for ch in text.chars() {
        if ch.is_ascii_digit() || ch == '.' {
            run.push(ch);
        } else {
            flush(&mut run, &mut out);
            out.push(ch);
        }
    }
    flush(&mut run, &mut out);
    out
}

/// A number as messages write it: the shortest round-trip form, in
/// exponent notation when very large or small (`1e308`, not 309 digits).
pub fn num(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

impl Error {
    /// This error with the parameter names of a [`Error::TooLarge`] hint
    /// (`plate_m_max or plate_n_max`) spelled by `spell`, as the caller's
    /// user writes them; words of a hint that are not one parameter name
    /// stay as they are.
    pub fn respelled(self, spell: Spell) -> Error {
        match self {
            Error::TooLarge {
                what,
                needed_bytes,
                limit_bytes,
                hint,
            } => {
                let is_name = |w: &str| {
                    w.contains('_')
                        && w.chars()
                            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
                };
                let hint = hint
                    .split(" or ")
                    .map(|w| if is_name(w) { spell(w) } else { w.to_string() })
                    .collect::<Vec<_>>()
                    .join(" or ");
                Error::TooLarge {
                    what,
                    needed_bytes,
                    limit_bytes,
                    hint,
                }
            }
            e => e,
        }
    }
}

/// How a layer spells a parameter of the library in its messages: the
/// command line as a flag (`plate_m_max` → `--m-max`), the Python binding
/// as a keyword (`m_max`). Recipes of the library that name what the user
/// set take one, so that a message names the option the user typed.
pub type Spell<'a> = &'a dyn Fn(&str) -> String;

/// An [`Error::InvalidParameter`].
pub fn invalid(name: &str, value: impl std::fmt::Display, reason: &str) -> Error {
    Error::InvalidParameter {
        name: quote(name, MAX_QUOTED),
        value: quote(&short_numbers(&value.to_string()), MAX_QUOTED),
        reason: short_numbers(reason),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_input_cannot_reach_the_terminal_raw() {
        assert_eq!(quote("a\x1b[2Jb", 80), "a\\x1b[2Jb");
        assert_eq!(quote("x\u{9b}y\r\n\t", 80), "x\\u{9b}y\\r\\n\\t");
        assert_eq!(quote("plain é", 80), "plain é");
        let long = "z".repeat(200);
        assert_eq!(
            quote(&long, 80),
            format!("{}... (200 characters)", "z".repeat(80))
        );
        assert_eq!(terminal_safe("line 1\nline\x07 2"), "line 1\nline\\x07 2");
        // Numbers written out in full come back in exponent form; others stay.
        let big = format!("{}", 1e81);
        let small = format!("{}", 1.5e-81);
        assert_eq!(
            short_numbers(&format!("--fmin {big} Hz, {small}, 12.5, 2024")),
            "--fmin 1e81 Hz, 1.5e-81, 12.5, 2024"
        );
        assert_eq!(short_numbers("v1.2.3 and 10.0.0.1"), "v1.2.3 and 10.0.0.1");
        let e = invalid("fit.free", "\x1b[2J", "is not a key").to_string();
        assert!(e.contains("\\x1b[2J") && !e.contains('\x1b'), "{e}");
        let e = file("f.csv", Some(3), "bad cell `\x1b]0;x\x07`").to_string();
        assert!(!e.contains('\x1b') && !e.contains('\x07'), "{e}");
    }
}
