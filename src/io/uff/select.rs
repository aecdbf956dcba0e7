//! Choosing one dataset of a file: the command line's `FILE`, `FILE#K` and
//! `FILE@resp:dir,ref:dir` ([`parse_source`], the one parser of that
//! syntax), and the dataset a [`Selection`] names among a file's datasets
//! 58 for a function type of any [`Kind`] (FRF, coherence, time history).

use super::{data_type, function_type, Dataset58, Dof};
use crate::error::{self, invalid, Result};

/// Which dataset of a file: the command line's `FILE`, `FILE#K` or
/// `FILE@resp:dir,ref:dir`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Selection {
    /// The file's only dataset of the function type looked for ([`Kind`];
    /// [`select`](fn@select): the only FRF, function type 4).
    Only,
    /// The K-th dataset 58, from 1, whatever its function type.
    Index(usize),
    /// The dataset of the function type looked for with these response
    /// and reference degrees of freedom.
    Dofs {
        /// Response node and direction.
        response: Dof,
        /// Reference node and direction.
        reference: Dof,
    },
}

/// What a [`Selection`] looks for: datasets 58 of one function type, with
/// the names messages give them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Kind {
    /// Function type of record 6 ([`function_type`]).
    pub function_type: i64,
    /// One of them in messages (`frf`).
    pub name: &'static str,
    /// Several of them in messages (`frfs`).
    pub plural: &'static str,
    /// For [`Selection::Only`] among several: the specific data type of
    /// the ordinate numerator that decides when exactly one dataset has
    /// it, and its name in messages.
    pub prefer_numerator: Option<(i64, &'static str)>,
}

impl Kind {
    /// Frequency response functions (function type 4).
    pub const FRF: Self = Self {
        function_type: function_type::FRF,
        name: "frf",
        plural: "frfs",
        prefer_numerator: None,
    };
    /// Coherence (function type 6).
    pub const COHERENCE: Self = Self {
        function_type: function_type::COHERENCE,
        name: "coherence",
        plural: "coherences",
        prefer_numerator: None,
    };
    /// Time histories (function type 1, time response).
    pub const TIME_HISTORY: Self = Self {
        function_type: function_type::TIME_RESPONSE,
        name: "time history",
        plural: "time histories",
        prefer_numerator: None,
    };
    /// A force history: a time history; among several, the only one of
    /// excitation force (numerator data type 13).
    pub const FORCE_HISTORY: Self = Self {
        prefer_numerator: Some((data_type::FORCE, "force")),
        ..Self::TIME_HISTORY
    };
}

fn parse_direction(s: &str) -> Option<i32> {
    let (sign, body) = match s.strip_prefix('-') {
        Some(b) => (-1, b),
        None => (1, s.strip_prefix('+').unwrap_or(s)),
    };
    let d = match body {
        "X" | "x" => 1,
        "Y" | "y" => 2,
        "Z" | "z" => 3,
        _ => body.parse::<i32>().ok().filter(|d| (0..=6).contains(d))?,
    };
    Some(sign * d)
}

fn parse_dof(s: &str) -> Option<Dof> {
    let (node, dir) = s.split_once(':')?;
    Some(Dof {
        node: node.trim().parse().ok()?,
        direction: parse_direction(dir.trim())?,
    })
}

/// Splits `FILE`, `FILE#K` or `FILE@resp:dir,ref:dir` into the file and
/// the selection. Directions are codes (`3`, `-3`) or `X`, `Y`, `Z` with
/// an optional sign. A suffix holding a path separator is part of the
/// file name.
pub fn parse_source(arg: &str) -> Result<(String, Selection)> {
    let Some(cut) = arg.rfind(['#', '@']) else {
        return Ok((arg.to_string(), Selection::Only));
    };
    let (path, mark_rest) = arg.split_at(cut);
    let rest = mark_rest.get(1..).unwrap_or_default();
    if rest.contains(['/', '\\']) {
        return Ok((arg.to_string(), Selection::Only));
    }
    let bad = |why: &str| invalid("measured data", arg, why);
    if path.is_empty() {
        return Err(bad("names no file before its selection"));
    }
    let sel = if mark_rest.starts_with('#') {
        match rest.parse::<usize>() {
            Ok(k) if k >= 1 => Selection::Index(k),
            _ => return Err(bad("`#K` takes the number of a dataset 58, from 1")),
        }
    } else {
        let parsed = rest
            .split_once(',')
            .and_then(|(r, f)| Some((parse_dof(r)?, parse_dof(f)?)));
        match parsed {
            Some((response, reference)) => Selection::Dofs {
                response,
                reference,
            },
            None => {
                return Err(bad(
                    "`@resp:dir,ref:dir` takes node numbers and directions (-6..6 or X, Y, Z with a sign), as `@101:+Z,1:+Z`",
                ))
            }
        }
    };
    Ok((path.to_string(), sel))
}

/// The datasets of a function type with these response and reference
/// degrees of freedom, in file order.
pub fn with_dofs(
    sets: &[Dataset58],
    function_type: i64,
    response: Dof,
    reference: Dof,
) -> impl Iterator<Item = &Dataset58> {
    sets.iter().filter(move |d| {
        d.function_type == function_type && d.response == response && d.reference == reference
    })
}

/// `#K (resp, ref)` of each dataset of `kind`, `none` when there is none.
fn list(sets: &[Dataset58], kind: Kind) -> String {
    let found: Vec<String> = sets
        .iter()
        .enumerate()
        .filter(|(_, d)| d.function_type == kind.function_type)
        .map(|(i, d)| format!("#{} ({}, {})", i + 1, d.response, d.reference))
        .collect();
    if found.is_empty() {
        "none".into()
    } else {
        found.join(", ")
    }
}

/// How many datasets an iterator yields: none, one, or several.
enum Found<'a> {
    None,
    One(&'a Dataset58),
    Several,
}

fn count<'a>(mut it: impl Iterator<Item = &'a Dataset58>) -> Found<'a> {
    match (it.next(), it.next()) {
        (Some(d), None) => Found::One(d),
        (None, _) => Found::None,
        _ => Found::Several,
    }
}

/// The dataset a selection names among a file's datasets 58 (as
/// [`read`](fn@super::read) returns them), looking for `kind`:
/// [`Selection::Only`] takes the file's one dataset of its function type
/// (among several, the one with [`Kind::prefer_numerator`] when exactly
/// one has it), [`Selection::Dofs`] the one of its function type with
/// those degrees of freedom, and [`Selection::Index`] the K-th dataset 58
/// whatever its type (the conversion that follows checks it). Errors name
/// the file and list the datasets of the kind (`#K (resp, ref)`).
pub fn select_kind<'a>(
    sets: &'a [Dataset58],
    sel: Selection,
    name: &str,
    kind: Kind,
) -> Result<&'a Dataset58> {
    if sets.is_empty() {
        return Err(error::file(name, None, "holds no dataset 58"));
    }
    let of_kind = || {
        sets.iter()
            .filter(move |d| d.function_type == kind.function_type)
    };
    let (one, several) = (kind.name, kind.plural);
    let fail = |reason: String| Err(error::file(name, None, reason));
    match sel {
        Selection::Index(k) => sets.get(k.wrapping_sub(1)).ok_or_else(|| {
            error::file(
                name,
                None,
                format!("#{k}: the file holds {} datasets 58", sets.len()),
            )
        }),
        Selection::Only => match count(of_kind()) {
            Found::One(d) => Ok(d),
            Found::None => fail(format!(
                "holds no {one} (dataset 58 of function type {})",
                kind.function_type
            )),
            Found::Several => {
                let Some((numerator, what)) = kind.prefer_numerator else {
                    return fail(format!(
                        "holds several {several} ({}); choose one with `#K` or `@resp:dir,ref:dir`",
                        list(sets, kind)
                    ));
                };
                match count(of_kind().filter(|d| d.numerator.data_type == numerator)) {
                    Found::One(d) => Ok(d),
                    _ => fail(format!(
                        "holds several {several} ({}) and not exactly one {what} among them; choose one with `#K` or `@resp:dir,ref:dir`",
                        list(sets, kind)
                    )),
                }
            }
        },
        Selection::Dofs {
            response,
            reference,
        } => match count(with_dofs(sets, kind.function_type, response, reference)) {
            Found::One(d) => Ok(d),
            Found::None => fail(format!(
                "holds no {one} with response {response} and reference {reference}; {several}: {}",
                list(sets, kind)
            )),
            Found::Several => fail(format!(
                "holds several {several} with response {response} and reference {reference}; choose one with `#K` ({})",
                list(sets, kind)
            )),
        },
    }
}

/// [`select_kind`] of an FRF (function type 4).
pub fn select<'a>(sets: &'a [Dataset58], sel: Selection, name: &str) -> Result<&'a Dataset58> {
    select_kind(sets, sel, name, Kind::FRF)
}

#[cfg(test)]
mod tests {
    use super::super::{data_type, read, write, Axis, Encoding, Header};
    use super::*;
    use num_complex::Complex64 as C;

    fn dof(node: i64) -> Dof {
        Dof {
            node,
            direction: super::super::PLUS_Z,
        }
    }

    fn header(response: i64) -> Header {
        Header {
            id_lines: [
                "selection test".into(),
                "".into(),
                "".into(),
                "".into(),
                "".into(),
            ],
            response: dof(response),
            reference: dof(1),
        }
    }

    const FREQS: [f64; 4] = [0.0, 10.0, 20.0, 30.0];
    const TIMES: [f64; 4] = [0.0, 0.25, 0.5, 0.75];
    const COH_101: [f64; 4] = [0.5, 0.75, 0.875, 1.0];
    const COH_102: [f64; 4] = [0.25, 0.5, 0.625, 0.125];
    const FORCE: [f64; 4] = [0.0, 1.0, 2.0, 1.0];
    const VELOCITY: [f64; 4] = [0.25, -0.5, 0.125, 0.0];

    fn coherence(response: i64, values: &[f64]) -> Dataset58 {
        let y: Vec<C> = values.iter().map(|&v| C::new(v, 0.0)).collect();
        let mut c = Dataset58::mobility(&header(response), &FREQS, &y);
        c.function_type = function_type::COHERENCE;
        c.complex = false;
        c
    }

    /// A file of two FRF-related datasets and two time histories for each
    /// of nodes 101 and 102, read back: #1 FRF 101, #2 coherence 101, #3
    /// force history at 1, #4 velocity history at 101, #5 coherence 102.
    fn file() -> Vec<Dataset58> {
        let frf = Dataset58::mobility(
            &header(101),
            &FREQS,
            &[
                C::new(0.5, -0.25),
                C::new(1.0, 0.0),
                C::new(0.0, 2.0),
                C::new(-1.0, 0.5),
            ],
        );
        let mut force = Dataset58::time_response(&header(1), &TIMES, &FORCE);
        force.numerator = Axis::new(data_type::FORCE, "Force", "N");
        let velocity = Dataset58::time_response(&header(101), &TIMES, &VELOCITY);
        let sets = [
            (frf, Encoding::Ascii),
            (coherence(101, &COH_101), Encoding::Binary),
            (force, Encoding::Ascii),
            (velocity, Encoding::Binary),
            (coherence(102, &COH_102), Encoding::Ascii),
        ];
        let bytes: Vec<u8> = sets
            .iter()
            .flat_map(|(d, enc)| write(d, *enc).unwrap())
            .collect();
        read(&bytes, "m.uff").unwrap()
    }

    fn re(d: &Dataset58) -> Vec<f64> {
        d.y.iter().map(|v| v.re).collect()
    }

    #[test]
    fn a_time_history_by_index_and_by_nodes() {
        let sets = file();
        let d = select_kind(&sets, Selection::Index(3), "m.uff", Kind::TIME_HISTORY).unwrap();
        assert_eq!(d.function_type, function_type::TIME_RESPONSE);
        assert_eq!(re(d), FORCE);
        assert_eq!(d.x, TIMES);
        let by_nodes = Selection::Dofs {
            response: dof(101),
            reference: dof(1),
        };
        let d = select_kind(&sets, by_nodes, "m.uff", Kind::TIME_HISTORY).unwrap();
        assert_eq!(d.origin.unwrap().index, 4);
        assert_eq!(re(d), VELOCITY);
        let (path, sel) = parse_source("m.uff@1:+Z,1:Z").unwrap();
        let d = select_kind(&sets, sel, &path, Kind::TIME_HISTORY).unwrap();
        assert_eq!(re(d), FORCE);
        // Two histories: the only force decides for a force history.
        let e = select_kind(&sets, Selection::Only, "m.uff", Kind::TIME_HISTORY)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "m.uff: holds several time histories (#3 (1:+3, 1:+3), #4 (101:+3, 1:+3)); choose one with `#K` or `@resp:dir,ref:dir`"
        );
        let d = select_kind(&sets, Selection::Only, "m.uff", Kind::FORCE_HISTORY).unwrap();
        assert_eq!(re(d), FORCE);
        let e = select_kind(
            &sets,
            Selection::Dofs {
                response: dof(7),
                reference: dof(1),
            },
            "m.uff",
            Kind::TIME_HISTORY,
        )
        .unwrap_err()
        .to_string();
        assert_eq!(
            e,
            "m.uff: holds no time history with response 7:+3 and reference 1:+3; time histories: #3 (1:+3, 1:+3), #4 (101:+3, 1:+3)"
        );
    }

    #[test]
    fn a_coherence_by_index_and_by_nodes() {
        let sets = file();
        let d = select_kind(&sets, Selection::Index(5), "m.uff", Kind::COHERENCE).unwrap();
        assert_eq!(d.function_type, function_type::COHERENCE);
        assert_eq!(re(d), COH_102);
        assert_eq!(d.x, FREQS);
        for (node, want) in [(101, COH_101), (102, COH_102)] {
            let sel = Selection::Dofs {
                response: dof(node),
                reference: dof(1),
            };
            let d = select_kind(&sets, sel, "m.uff", Kind::COHERENCE).unwrap();
            assert_eq!((d.response, re(d)), (dof(node), want.to_vec()));
            let found: Vec<usize> = with_dofs(&sets, function_type::COHERENCE, dof(node), dof(1))
                .map(|d| d.origin.unwrap().index)
                .collect();
            assert_eq!(found, [if node == 101 { 2 } else { 5 }]);
        }
        let e = select_kind(&sets, Selection::Only, "m.uff", Kind::COHERENCE)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "m.uff: holds several coherences (#2 (101:+3, 1:+3), #5 (102:+3, 1:+3)); choose one with `#K` or `@resp:dir,ref:dir`"
        );
        // The FRF is the file's only one.
        let d = select(&sets, Selection::Only, "m.uff").unwrap();
        assert_eq!(d.y[2], C::new(0.0, 2.0));
    }

    #[test]
    fn several_of_one_kind_and_nodes_are_refused() {
        let mut sets = file();
        sets.push(sets[1].clone());
        let sel = Selection::Dofs {
            response: dof(101),
            reference: dof(1),
        };
        let e = select_kind(&sets, sel, "m.uff", Kind::COHERENCE)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "m.uff: holds several coherences with response 101:+3 and reference 1:+3; choose one with `#K` (#2 (101:+3, 1:+3), #5 (102:+3, 1:+3), #6 (101:+3, 1:+3))"
        );
        let e = select_kind(&sets[..2], Selection::Only, "m.uff", Kind::FORCE_HISTORY)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "m.uff: holds no time history (dataset 58 of function type 1)"
        );
        let mut two_forces = sets.clone();
        two_forces.push(sets[2].clone());
        let e = select_kind(&two_forces, Selection::Only, "m.uff", Kind::FORCE_HISTORY)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("and not exactly one force among them; choose one with `#K`"),
            "{e}"
        );
    }
}
