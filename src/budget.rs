//! The one memory budget every large allocation is checked against, on the
//! command line and in the Python binding: half of the smallest of
//!
//! * the machine's available memory (`MemAvailable` of `/proc/meminfo`);
//! * the headroom under the process's address-space limit (`RLIMIT_AS`, as
//!   `/proc/self/limits` states it, less the address space already mapped,
//!   `VmSize` of `/proc/self/status`);
//! * the headroom under the cgroup's memory limit (`memory.max` less
//!   `memory.current` of the process's cgroup v2, or `memory.limit_in_bytes`
//!   less `memory.usage_in_bytes` of cgroup v1),
//!
//! each where the system states it (8 GiB where none does). Half, because a
//! command holds its inputs, its results and the allocator's slack beside the
//! one array a check names. The readers are pure functions of the files'
//! texts, tested on their own; this module reads the files.

use std::fs;

/// What the system says, bytes; `None` where a source is absent or
/// unlimited.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Sources {
    /// `MemAvailable`.
    pub available: Option<u128>,
    /// `RLIMIT_AS` less `VmSize`.
    pub address_space: Option<u128>,
    /// The cgroup's limit less its usage.
    pub cgroup: Option<u128>,
}

/// The budget where no source states a limit.
pub const FALLBACK_BYTES: u128 = 8 << 30;

impl Sources {
    /// Reads the sources of this process.
    pub fn read() -> Self {
        let text = |p: &str| fs::read_to_string(p).ok();
        let available = text("/proc/meminfo").and_then(|s| kib_field(&s, "MemAvailable:"));
        let vm_size = text("/proc/self/status").and_then(|s| kib_field(&s, "VmSize:"));
        let address_space = text("/proc/self/limits")
            .and_then(|s| address_space_limit(&s))
            .map(|lim| lim.saturating_sub(vm_size.unwrap_or(0)));
        Self {
            available,
            address_space,
            cgroup: cgroup_headroom(),
        }
    }

    /// Half the smallest stated source ([`FALLBACK_BYTES`] where none is).
    pub fn budget_bytes(&self) -> u128 {
        [self.available, self.address_space, self.cgroup]
            .into_iter()
            .flatten()
            .min()
            .map_or(FALLBACK_BYTES, |b| b / 2)
    }

    /// Which source sets the budget, in words, for messages.
    pub fn limiting(&self) -> &'static str {
        let all = [
            (self.available, "half the available memory"),
            (
                self.address_space,
                "half the headroom under the address-space limit (ulimit -v)",
            ),
            (
                self.cgroup,
                "half the headroom under the cgroup's memory limit",
            ),
        ];
        all.iter()
            .filter_map(|(v, w)| v.map(|v| (v, *w)))
            .min_by_key(|(v, _)| *v)
            .map_or("the 8 GiB default (no memory limit is stated)", |(_, w)| w)
    }
}

/// The budget of this process, bytes (see the module doc).
pub fn memory_limit_bytes() -> u128 {
    Sources::read().budget_bytes()
}

/// Refuses an allocation of `needed_bytes` (`None`: beyond counting) above
/// [`memory_limit_bytes`], before anything is allocated: `what` says what
/// it is, `hint` which parameters to reduce, spelled as the caller's user
/// writes them.
pub fn check(what: &str, needed_bytes: Option<u128>, hint: &str) -> crate::error::Result<()> {
    let limit = memory_limit_bytes();
    let needed = needed_bytes.unwrap_or(u128::MAX);
    if needed > limit {
        return Err(crate::error::Error::TooLarge {
            what: what.into(),
            needed_bytes: needed,
            limit_bytes: limit,
            hint: hint.into(),
        });
    }
    Ok(())
}

/// [`check`] of a frequency grid of `bins` bins and its results.
pub fn check_bins(bins: usize, hint: &str) -> crate::error::Result<()> {
    check(
        &format!("a grid of {bins} frequency bins and its results"),
        (bins as u128).checked_mul(crate::grid::BYTES_PER_BIN),
        hint,
    )
}

/// [`check`] of a plate modal set of truncation `t`.
pub fn check_plate_set(t: crate::model::plate::Truncation, hint: &str) -> crate::error::Result<()> {
    check(
        &format!(
            "plate modal set with (m_max, n_max) = ({}, {})",
            t.m_max, t.n_max
        ),
        t.n_pairs()
            .map(|n| n as u128 * crate::modal::ModalSet::BYTES_PER_MODE as u128),
        hint,
    )
}

/// A `NAME:  N kB` field of `/proc/meminfo` or `/proc/self/status`, bytes.
pub fn kib_field(text: &str, name: &str) -> Option<u128> {
    text.lines()
        .find(|l| l.starts_with(name))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<u128>().ok())
        .map(|k| k * 1024)
}

/// The soft address-space limit of `/proc/self/limits`, bytes; `None` when
/// unlimited or absent.
pub fn address_space_limit(text: &str) -> Option<u128> {
    let line = text.lines().find(|l| l.starts_with("Max address space"))?;
    let soft = line["Max address space".len()..]
        .split_whitespace()
        .next()?;
    soft.parse::<u128>().ok()
}

/// A cgroup memory file's value: bytes, or `None` for `max` (v2) or a
/// v1 "no limit" (at or above 2⁶² bytes).
pub fn cgroup_value(text: &str) -> Option<u128> {
    let v = text.trim().parse::<u128>().ok()?;
    (v < 1 << 62).then_some(v)
}

/// The path of this process's cgroup v2 (`0::/path` of `/proc/self/cgroup`).
pub fn cgroup_v2_path(text: &str) -> Option<&str> {
    text.lines().find_map(|l| l.strip_prefix("0::"))
}

fn cgroup_headroom() -> Option<u128> {
    let read = |p: String| fs::read_to_string(p).ok();
    if let Some(own) = read("/proc/self/cgroup".into()) {
        if let Some(path) = cgroup_v2_path(&own) {
            let dir = format!("/sys/fs/cgroup{}", path.trim_end_matches('/'));
            if let Some(max) = read(format!("{dir}/memory.max")).and_then(|t| cgroup_value(&t)) {
                let used = read(format!("{dir}/memory.current"))
                    .and_then(|t| cgroup_value(&t))
                    .unwrap_or(0);
                return Some(max.saturating_sub(used));
            }
        }
    }
    let v1 = "/sys/fs/cgroup/memory";
    let max = read(format!("{v1}/memory.limit_in_bytes")).and_then(|t| cgroup_value(&t))?;
    let used = read(format!("{v1}/memory.usage_in_bytes"))
        .and_then(|t| cgroup_value(&t))
        .unwrap_or(0);
    Some(max.saturating_sub(used))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readers_parse_the_files_as_the_kernel_writes_them() {
        let meminfo =
            "MemTotal:       24000000 kB\nMemFree:  100 kB\nMemAvailable:   20000000 kB\n";
        assert_eq!(kib_field(meminfo, "MemAvailable:"), Some(20_000_000 * 1024));
        let limits = "Limit                     Soft Limit           Hard Limit           Units     \n\
                      Max cpu time              unlimited            unlimited            seconds   \n\
                      Max address space         8192000000           unlimited            bytes     \n";
        assert_eq!(address_space_limit(limits), Some(8_192_000_000));
        let unlimited = limits.replace("8192000000          ", "unlimited           ");
        assert_eq!(address_space_limit(&unlimited), None);
        assert_eq!(cgroup_value("max\n"), None);
        assert_eq!(cgroup_value("1073741824\n"), Some(1 << 30));
        assert_eq!(cgroup_value("9223372036854771712\n"), None);
        assert_eq!(
            cgroup_v2_path("0::/user.slice/a.scope\n"),
            Some("/user.slice/a.scope")
        );
        assert_eq!(cgroup_v2_path("12:memory:/x\n"), None);
    }

    #[test]
    fn the_budget_is_half_the_smallest_source() {
        let s = Sources {
            available: Some(20 << 30),
            address_space: Some(8 << 30),
            cgroup: Some(12 << 30),
        };
        assert_eq!(s.budget_bytes(), 4 << 30);
        assert!(s.limiting().contains("address-space"));
        let none = Sources::default();
        assert_eq!(none.budget_bytes(), FALLBACK_BYTES);
        assert!(none.limiting().contains("8 GiB"));
        let only = Sources {
            cgroup: Some(2 << 30),
            ..Sources::default()
        };
        assert_eq!(only.budget_bytes(), 1 << 30);
    }
}
