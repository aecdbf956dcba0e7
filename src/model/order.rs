//! The highest circumferential order of a truncation, and the bound every
//! truncation is held to.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The highest order a truncation may name (`truncation.*_max`), so that
/// every loop over orders is bounded before it starts: 10⁷ orders reach
/// far beyond any frequency the models serve (the ring's n = 10⁷ lies near
/// 10¹¹ Hz), and a mode table or an exact reference of that many orders
/// still takes seconds.
pub const MAX_ORDER: usize = 10_000_000;

/// The highest circumferential order of a truncation, or every order (the
/// closed-form sum of docs/model.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// Orders `0..=max`.
    Finite(usize),
    /// Every order, summed in closed form.
    Exact,
}

impl Order {
    /// The finite value, or `fallback` for [`Order::Exact`].
    pub fn finite_or(self, fallback: usize) -> usize {
        match self {
            Order::Finite(m) => m,
            Order::Exact => fallback,
        }
    }

    /// The finite value, `None` for [`Order::Exact`].
    pub fn finite(self) -> Option<usize> {
        match self {
            Order::Finite(m) => Some(m),
            Order::Exact => None,
        }
    }

    /// Parses `inf` (or `infinity`, `infinite`, `exact`, in any case) or a
    /// whole number.
    pub fn parse(s: &str) -> std::result::Result<Self, String> {
        let t = s.trim();
        match t.to_ascii_lowercase().as_str() {
            "inf" | "+inf" | "infinity" | "infinite" | "exact" => Ok(Order::Exact),
            _ => t
                .parse::<usize>()
                .map(Order::Finite)
                .map_err(|_| format!("`{t}` is neither a whole number >= 0 nor `inf`")),
        }
    }
}

impl std::fmt::Display for Order {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Order::Finite(m) => write!(f, "{m}"),
            Order::Exact => f.write_str("inf"),
        }
    }
}

impl Serialize for Order {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            Order::Finite(m) => s.serialize_u64(*m as u64),
            Order::Exact => s.serialize_str("inf"),
        }
    }
}

impl<'de> Deserialize<'de> for Order {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Order;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a whole number >= 0 or \"inf\"")
            }
            fn visit_u64<E: serde::de::Error>(self, n: u64) -> std::result::Result<Order, E> {
                usize::try_from(n).map(Order::Finite).map_err(E::custom)
            }
            fn visit_i64<E: serde::de::Error>(self, n: i64) -> std::result::Result<Order, E> {
                u64::try_from(n)
                    .map_err(|_| {
                        E::custom(format!(
                            "{n} is negative: expected a whole number >= 0 or \"inf\""
                        ))
                    })
                    .and_then(|n| self.visit_u64(n))
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> std::result::Result<Order, E> {
                Order::parse(s).map_err(E::custom)
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod order_tests {
    use super::Order;

    #[test]
    fn infinity_is_read_in_any_case_and_numbers_as_they_are() {
        for s in ["inf", "Inf", "INF", " inf ", "+inf", "Infinity", "exact"] {
            assert_eq!(Order::parse(s), Ok(Order::Exact), "{s:?}");
        }
        assert_eq!(Order::parse(" 40 "), Ok(Order::Finite(40)));
        let e = Order::parse("-3").unwrap_err();
        assert!(e.contains("`-3`") && e.contains("whole number"), "{e}");
        let e = Order::parse("Infx").unwrap_err();
        assert!(e.contains("`Infx`"), "{e}");
    }
}
