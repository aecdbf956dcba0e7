//! The command reference, generated from the argument parser's own
//! definitions: README's options table is this module's output (a test
//! fails when README's copy is stale), so the documentation cannot drift
//! from what the commands accept.

use super::Cli;
use clap::{Arg, Command, CommandFactory};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Every command that runs, by its full name (`map line`), with its
/// options in declaration order.
fn commands() -> Vec<(String, Command)> {
    fn walk(prefix: &str, c: &Command, out: &mut Vec<(String, Command)>) {
        for s in c.get_subcommands() {
            if s.is_hide_set() || s.get_name() == "help" {
                continue;
            }
            let name = if prefix.is_empty() {
                s.get_name().to_string()
            } else {
                format!("{prefix} {}", s.get_name())
            };
            if s.has_subcommands() {
                walk(&name, s, out);
            } else {
                out.push((name, s.clone()));
            }
        }
    }
    let mut root = Cli::command();
    root.build();
    let mut out = Vec::new();
    walk("", &root, &mut out);
    out
}

/// The option as it is typed: `--m-max <M>`, `-q, --quiet`, with its
/// possible values where they are a closed list.
fn spelling(a: &Arg) -> String {
    let mut s = String::new();
    if let Some(c) = a.get_short() {
        let _ = write!(s, "-{c}");
        if a.get_long().is_some() {
            s.push_str(", ");
        }
    }
    if let Some(l) = a.get_long() {
        let _ = write!(s, "--{l}");
    }
    if a.get_action().takes_values() {
        let values: Vec<String> = a
            .get_possible_values()
            .iter()
            .filter(|v| !v.is_hide_set())
            .map(|v| v.get_name().to_string())
            .collect();
        if !values.is_empty() {
            let _ = write!(s, " {}", values.join("|"));
        } else if let Some(names) = a.get_value_names() {
            for n in names {
                let _ = write!(s, " {n}");
            }
        }
    }
    s
}

/// One paragraph of help text: the first, whitespace collapsed.
fn paragraph(text: &str) -> String {
    let first = text.split("\n\n").next().unwrap_or("");
    first.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Text safe inside a markdown table cell.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// What an option means: its help, with the meaning of each possible value
/// where they have one.
fn meaning(a: &Arg) -> String {
    let mut m = paragraph(&a.get_help().map(|h| h.to_string()).unwrap_or_default());
    let values: Vec<String> = a
        .get_possible_values()
        .iter()
        .filter(|v| !v.is_hide_set())
        .filter_map(|v| {
            v.get_help()
                .map(|h| format!("`{}`: {}", v.get_name(), paragraph(&h.to_string())))
        })
        .collect();
    if !values.is_empty() {
        if !m.is_empty() {
            m.push_str(". Values: ");
        }
        m.push_str(&values.join("; "));
    }
    m
}

/// README's options table: one row per option and meaning, with its default
/// and the commands that take it (an option whose meaning differs between
/// commands has a row per meaning), in the order the options first appear.
pub fn options_table() -> String {
    let commands = commands();
    let n_commands = commands
        .iter()
        .filter(|(_, c)| {
            c.get_arguments()
                .any(|a| a.get_long().is_some_and(|l| l != "help"))
        })
        .count();
    // (spelling, meaning, default) -> commands taking it, in first-seen order.
    let mut order: Vec<(String, String, String)> = Vec::new();
    let mut taken: BTreeMap<(String, String, String), Vec<String>> = BTreeMap::new();
    for (name, c) in &commands {
        for a in c.get_arguments() {
            if a.is_hide_set()
                || a.is_positional()
                || matches!(a.get_id().as_str(), "help" | "version")
            {
                continue;
            }
            // A switch's default (off) says nothing.
            let default = if !a.get_action().takes_values() {
                String::new()
            } else {
                a.get_default_values()
                    .iter()
                    .map(|v| v.to_string_lossy().into_owned())
                    .collect::<Vec<_>>()
                    .join(",")
            };
            let key = (spelling(a), meaning(a), default);
            let list = taken.entry(key.clone()).or_default();
            if list.is_empty() {
                order.push(key);
            }
            list.push(name.clone());
        }
    }
    let mut t = String::from("| option | meaning | default | taken by |\n|---|---|---|---|\n");
    for key in &order {
        let by = &taken[key];
        let by = if by.len() == n_commands {
            "every command".to_string()
        } else {
            by.iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let default = if key.2.is_empty() {
            String::new()
        } else {
            format!("`{}`", key.2)
        };
        let _ = writeln!(
            t,
            "| `{}` | {} | {} | {} |",
            cell(&key.0),
            cell(&key.1),
            cell(&default),
            by
        );
    }
    t
}

/// The full names of the commands that run (`sweep`, `map line`, ...).
pub fn command_names() -> Vec<String> {
    commands().into_iter().map(|(n, _)| n).collect()
}

/// The commands, each with its one-line summary, as a markdown list.
pub fn command_list() -> String {
    let mut s = String::new();
    for (name, c) in commands() {
        let about = c.get_about().map(|a| a.to_string()).unwrap_or_default();
        let _ = writeln!(s, "* `tiresweep {name}`: {}", paragraph(&about));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_flag_of_every_command_is_listed() {
        let table = options_table();
        for (name, c) in commands() {
            for a in c.get_arguments() {
                if let Some(l) = a.get_long() {
                    if l == "help" || a.is_hide_set() {
                        continue;
                    }
                    assert!(
                        table.lines().any(|row| {
                            let flag = row.contains(&format!("--{l} "))
                                || row.contains(&format!("--{l}`"));
                            flag && (row.contains(&format!("`{name}`"))
                                || row.contains("every command"))
                        }),
                        "--{l} of {name} is missing"
                    );
                }
            }
        }
    }
}
