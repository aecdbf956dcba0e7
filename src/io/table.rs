//! A table written twice from one list of cells: aligned columns for the
//! terminal and CSV for files, so that a row is written once.
//!
//! The CSV holds every number in shortest round-trip form (as the rest of
//! `io::csv`); the terminal table rounds each number to its column's
//! decimals.

use std::fmt::Write as _;

/// One column: its CSV name, its terminal title and width, and how its
/// numbers are rounded on the terminal.
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// The CSV header's name.
    pub csv: &'static str,
    /// The terminal table's title.
    pub title: &'static str,
    /// The terminal width, characters.
    pub width: usize,
    /// Left-aligned on the terminal (text), else right-aligned.
    pub left: bool,
    /// Decimals of a number on the terminal.
    pub decimals: usize,
}

impl Column {
    /// A left-aligned text column.
    pub const fn text(csv: &'static str, title: &'static str, width: usize) -> Self {
        Self {
            csv,
            title,
            width,
            left: true,
            decimals: 0,
        }
    }

    /// A right-aligned column of whole numbers.
    pub const fn int(csv: &'static str, title: &'static str, width: usize) -> Self {
        Self {
            csv,
            title,
            width,
            left: false,
            decimals: 0,
        }
    }

    /// A right-aligned column of numbers shown to `decimals` places.
    pub const fn num(
        csv: &'static str,
        title: &'static str,
        width: usize,
        decimals: usize,
    ) -> Self {
        Self {
            csv,
            title,
            width,
            left: false,
            decimals,
        }
    }
}

/// One cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Text, or a whole number as text.
    Text(String),
    /// A number: full precision in CSV, rounded on the terminal.
    Num(f64),
}

impl From<&str> for Cell {
    fn from(s: &str) -> Self {
        Cell::Text(s.to_string())
    }
}

impl From<usize> for Cell {
    fn from(n: usize) -> Self {
        Cell::Text(n.to_string())
    }
}

impl From<f64> for Cell {
    fn from(x: f64) -> Self {
        Cell::Num(x)
    }
}

/// The terminal table: titles, then one line a row, columns one space
/// apart.
pub fn text(columns: &[Column], rows: &[Vec<Cell>]) -> String {
    let mut out = String::new();
    let line = |out: &mut String, cells: &mut dyn Iterator<Item = (Column, String)>| {
        let parts: Vec<String> = cells
            .map(|(c, s)| {
                if c.left {
                    format!("{s:<w$}", w = c.width)
                } else {
                    format!("{s:>w$}", w = c.width)
                }
            })
            .collect();
        let _ = writeln!(out, "{}", parts.join(" "));
    };
    line(
        &mut out,
        &mut columns.iter().map(|c| (*c, c.title.to_string())),
    );
    for row in rows {
        line(
            &mut out,
            &mut columns.iter().zip(row).map(|(c, cell)| {
                let s = match cell {
                    Cell::Text(t) => t.clone(),
                    Cell::Num(x) => format!("{x:.d$}", d = c.decimals),
                };
                (*c, s)
            }),
        );
    }
    out
}

/// The CSV rows under their header (no metadata).
pub fn csv(columns: &[Column], rows: &[Vec<Cell>]) -> String {
    let mut out = columns.iter().map(|c| c.csv).collect::<Vec<_>>().join(",");
    out.push('\n');
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .map(|cell| match cell {
                Cell::Text(t) => t.clone(),
                Cell::Num(x) => x.to_string(),
            })
            .collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both forms of one row, against the formats written by hand.
    #[test]
    fn one_row_two_forms() {
        let cols = [
            Column::text("model", "model", 6),
            Column::int("n", "order", 5),
            Column::num("freq_hz", "freq (Hz)", 10, 2),
        ];
        let rows = vec![vec![
            Cell::from("ring"),
            Cell::from(3usize),
            Cell::from(101.23456),
        ]];
        assert_eq!(
            text(&cols, &rows),
            format!(
                "{:<6} {:>5} {:>10}\n{:<6} {:>5} {:>10.2}\n",
                "model", "order", "freq (Hz)", "ring", 3, 101.23456
            )
        );
        assert_eq!(csv(&cols, &rows), "model,n,freq_hz\nring,3,101.23456\n");
    }
}
