//! Files: staged writes (temporary name, renamed when complete) and the CSV
//! formats.
//!
//! **Invariant:** a command either writes every one of its files or none;
//! a half-written file never carries the final name.

pub mod csv;
pub mod frfset;
pub mod measured;
pub mod npy;
pub mod table;
pub mod uff;

use anyhow::{Context, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The largest measured file (FRF, coherence, modal table, force history)
/// read, bytes: far above any measurement's size, far below what would
/// exhaust the memory budget while it is parsed.
pub const MAX_MEASURED_BYTES: u64 = 256 << 20;

/// Reads a file of at most `limit` bytes, `what` naming it in messages: at
/// most one byte more is read, so a file that never ends (`/dev/zero`, a
/// device, a huge sparse file) is refused without reading it (a device
/// reports size 0, so the size on disk is not asked).
pub fn read_limited_bytes(path: &Path, limit: u64, what: &str) -> crate::error::Result<Vec<u8>> {
    use std::io::Read;
    let name = path.display().to_string();
    let cannot =
        |e: std::io::Error| crate::error::file(&name, None, format!("cannot read {what}: {e}"));
    let f = fs::File::open(path).map_err(cannot)?;
    let mut bytes = Vec::new();
    f.take(limit + 1).read_to_end(&mut bytes).map_err(cannot)?;
    if bytes.len() as u64 > limit {
        return Err(crate::error::file(
            &name,
            None,
            format!("is larger than {limit} bytes, the most a {what} may hold"),
        ));
    }
    Ok(bytes)
}

/// The largest parameter file read, bytes.
pub const MAX_PARAMS_BYTES: u64 = 1 << 20;

/// [`read_limited_bytes`] of a text file: not UTF-8 is an error naming it;
/// a byte-order mark at the start (as spreadsheet exports write one) is
/// dropped ([`strip_bom`]).
pub fn read_limited_text(path: &Path, limit: u64, what: &str) -> crate::error::Result<String> {
    let bytes = read_limited_bytes(path, limit, what)?;
    String::from_utf8(bytes)
        .map(|t| strip_bom(&t).to_string())
        .map_err(|_| {
            crate::error::file(
                &path.display().to_string(),
                None,
                format!("{what} is not UTF-8 text"),
            )
        })
}

/// `text` without the UTF-8 byte-order mark `U+FEFF` at its start, which
/// spreadsheet programs write before a CSV's first column name.
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Reads and parses a parameter file within [`MAX_PARAMS_BYTES`]; errors
/// name the file, line, column and key (the command line and the Python
/// binding both read parameter files here). The parameters are not yet
/// validated: [`crate::params::Config::validate`] checks them after
/// options are applied.
pub fn load_config(path: &Path) -> crate::error::Result<crate::params::Config> {
    let text = read_limited_text(path, MAX_PARAMS_BYTES, "parameter file")?;
    crate::params::Config::from_toml(&text).map_err(|e| {
        let (at, words) = crate::params::Config::toml_error_words(&text, &e);
        crate::error::file_at(
            &path.display().to_string(),
            at.map(|a| a.0),
            at.map(|a| a.1),
            words,
        )
    })
}

/// Every partial file of this process that is not yet committed or
/// removed: what an interrupted run must delete ([`remove_partials`]).
static PARTIALS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn partials() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PARTIALS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes every partial file of this process; for a signal handler of the
/// command line (SIGINT, SIGTERM), which then exits.
pub fn remove_partials() {
    for p in partials().drain(..) {
        let _ = fs::remove_file(p);
    }
}

/// The environment variable that makes a run wait (up to a minute) once its
/// first partial file exists, after writing the path of that file to the
/// file the variable names: a deterministic pause for tests of
/// interruption.
pub const PAUSE_ENV: &str = "TIRESWEEP_PAUSE_AFTER_FIRST_PARTIAL";

/// The marker of a partial file: `.{name}.partial-{pid}.{ext}`.
const PARTIAL_MARK: &str = ".partial-";

/// The process id in a partial file's name, if it is one.
fn partial_owner(file_name: &str) -> Option<u32> {
    let rest = file_name.strip_prefix('.')?;
    let at = rest.rfind(PARTIAL_MARK)?;
    let tail = &rest[at + PARTIAL_MARK.len()..];
    tail.split('.').next()?.parse().ok()
}

/// True when a process `pid` is running (Linux: `/proc/PID`); elsewhere
/// every owner counts as running, so nothing is removed.
fn alive(pid: u32) -> bool {
    if !Path::new("/proc/self").exists() {
        return true;
    }
    Path::new(&format!("/proc/{pid}")).exists()
}

/// Removes the partial files in `dir` whose owning process is gone (a run
/// that was killed); those of runs still going are left alone.
fn remove_orphans(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(pid) = name.to_str().and_then(partial_owner) else {
            continue;
        };
        if pid != std::process::id() && !alive(pid) {
            let _ = fs::remove_file(e.path());
        }
    }
}

/// What a command's manifest records: the files it wrote, the command line,
/// the time and the version.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Manifest {
    /// The command, e.g. `sweep` or `map-line`.
    pub command: String,
    /// tiresweep's version.
    pub version: String,
    /// The command line.
    pub args: Vec<String>,
    /// When the run committed, UTC, ISO 8601.
    pub time_utc: String,
    /// The files written, names within the output directory.
    pub files: Vec<String>,
}

/// A set of output files written under temporary names and renamed into
/// place by [`Staged::commit`]. Dropped without commit, it removes them
/// (and the directories it created).
///
/// Every command writes `manifest-{command}.json` with its files; a run
/// removes the files its command's previous manifest lists and it does not
/// rewrite, so that a directory never mixes two runs of one command, while
/// other commands' files stay untouched.
pub struct Staged {
    dir: PathBuf,
    command: String,
    files: Vec<(PathBuf, PathBuf)>,
    created_dirs: Vec<PathBuf>,
    committed: bool,
}

impl Staged {
    /// Prepares `dir` (created when missing) for `command`'s outputs. Fails,
    /// naming the path, when it cannot be created or written to. Partial
    /// files left there by killed runs are removed.
    pub fn new(dir: &Path, command: &str) -> Result<Self> {
        // The directories this creates, innermost first, to remove on failure.
        let mut created_dirs = Vec::new();
        let mut d = Some(dir);
        while let Some(p) = d {
            if p.as_os_str().is_empty() || p.exists() {
                break;
            }
            created_dirs.push(p.to_path_buf());
            d = p.parent();
        }
        let staged = Self {
            dir: dir.to_path_buf(),
            command: command.to_string(),
            files: Vec::new(),
            created_dirs,
            committed: false,
        };
        fs::create_dir_all(dir)
            .with_context(|| format!("cannot create output directory {}", dir.display()))?;
        let probe = dir.join(format!(".tiresweep-probe-{}", std::process::id()));
        fs::write(&probe, b"")
            .with_context(|| format!("output directory {} is not writable", dir.display()))?;
        let _ = fs::remove_file(&probe);
        remove_orphans(dir);
        Ok(staged)
    }

    /// Final path of `name` in the output directory.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// A temporary path for `name`, to be renamed on commit; the caller
    /// writes it (for instance a plot backend). The file exists (empty) on
    /// return. A name staged twice is an error.
    pub fn temp_path(&mut self, name: &str) -> Result<PathBuf> {
        let fin = self.dir.join(name);
        if self.files.iter().any(|(_, f)| *f == fin) {
            anyhow::bail!("output {name} would be written twice by one run");
        }
        let ext = Path::new(name)
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("tmp");
        let temp = self
            .dir
            .join(format!(".{name}{PARTIAL_MARK}{}.{ext}", std::process::id()));
        partials().push(temp.clone());
        self.files.push((temp.clone(), fin));
        fs::File::create(&temp).with_context(|| format!("cannot create {}", temp.display()))?;
        if self.files.len() == 1 {
            if let Some(marker) = std::env::var_os(PAUSE_ENV) {
                let _ = fs::write(&marker, temp.display().to_string());
                std::thread::sleep(std::time::Duration::from_secs(60));
            }
        }
        Ok(temp)
    }

    /// Writes `bytes` to `name` (under its temporary name).
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        let temp = self.temp_path(name)?;
        let mut f =
            fs::File::create(&temp).with_context(|| format!("cannot create {}", temp.display()))?;
        f.write_all(bytes)
            .with_context(|| format!("cannot write {name} ({})", temp.display()))?;
        f.sync_all().ok();
        Ok(())
    }

    fn manifest_name(&self) -> String {
        format!("manifest-{}.json", self.command)
    }

    /// The files of this command's previous manifest in the directory.
    fn previous_files(&self) -> Vec<String> {
        fs::read_to_string(self.dir.join(self.manifest_name()))
            .ok()
            .and_then(|t| serde_json::from_str::<Manifest>(&t).ok())
            .map(|m| m.files)
            .unwrap_or_default()
    }

    /// Writes the manifest and renames every staged file into place, all or
    /// nothing: a file the set replaces is kept aside until every rename has
    /// succeeded, and put back if one fails. Then removes the files of this
    /// command's previous run that this one did not rewrite. Returns the
    /// final paths.
    pub fn commit(mut self) -> Result<Vec<PathBuf>> {
        let mut names: Vec<String> = self
            .files
            .iter()
            .filter_map(|(_, f)| f.file_name().map(|n| n.to_string_lossy().into_owned()))
            .collect();
        let manifest_name = self.manifest_name();
        names.push(manifest_name.clone());
        let manifest = Manifest {
            command: self.command.clone(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            args: std::env::args().collect(),
            time_utc: utc_now(),
            files: names.clone(),
        };
        let text = serde_json::to_string_pretty(&manifest).context("cannot write the manifest")?;
        self.write(&manifest_name, text.as_bytes())?;
        let stale: Vec<String> = self
            .previous_files()
            .into_iter()
            .filter(|f| !names.contains(f) && !f.contains('/') && !f.contains('\\'))
            .collect();

        let pid = std::process::id();
        let mut aside: Vec<(PathBuf, PathBuf)> = Vec::new();
        let mut done: Vec<PathBuf> = Vec::new();
        let mut failure = None;
        for (temp, fin) in &self.files {
            if fin.is_dir() {
                let e = std::io::Error::other("a directory has the output's name");
                failure = Some((e, temp.clone(), fin.clone()));
                break;
            }
            if fin.exists() {
                let keep = fin.with_file_name(format!(
                    ".{}.old-{pid}",
                    fin.file_name()
                        .map(|n| n.to_string_lossy())
                        .unwrap_or_default()
                ));
                if let Err(e) = fs::rename(fin, &keep) {
                    failure = Some((e, fin.clone(), fin.clone()));
                    break;
                }
                aside.push((keep, fin.clone()));
            }
            if let Err(e) = fs::rename(temp, fin) {
                failure = Some((e, temp.clone(), fin.clone()));
                break;
            }
            done.push(fin.clone());
        }
        if let Some((e, from, to)) = failure {
            for f in &done {
                let _ = fs::remove_file(f);
            }
            for (keep, fin) in &aside {
                let _ = fs::rename(keep, fin);
            }
            return Err(anyhow::Error::new(e).context(format!(
                "cannot rename {} to {}; the previous outputs are left as they were",
                from.display(),
                to.display()
            )));
        }
        for (keep, _) in &aside {
            let _ = fs::remove_file(keep);
        }
        for f in stale {
            let _ = fs::remove_file(self.dir.join(f));
        }
        let mut reg = partials();
        reg.retain(|p| !self.files.iter().any(|(t, _)| t == p));
        drop(reg);
        self.committed = true;
        Ok(done)
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        let mut reg = partials();
        for (temp, _) in &self.files {
            let _ = fs::remove_file(temp);
            reg.retain(|p| p != temp);
        }
        drop(reg);
        for d in &self.created_dirs {
            let _ = fs::remove_dir(d);
        }
    }
}

/// The current time, UTC, as `YYYY-MM-DDTHH:MM:SSZ`.
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    utc_string(secs)
}

/// Seconds since the Unix epoch as `YYYY-MM-DDTHH:MM:SSZ`.
fn utc_string(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partial_names_carry_their_owner() {
        assert_eq!(partial_owner(".plate.csv.partial-1234.csv"), Some(1234));
        assert_eq!(partial_owner(".map.npy.partial-7.npy"), Some(7));
        assert_eq!(partial_owner("plate.csv"), None);
        assert_eq!(partial_owner(".x.partial-abc.csv"), None);
    }

    #[test]
    fn utc_strings_are_civil_dates() {
        // Epoch seconds from an independent calendar (Python's calendar.timegm).
        assert_eq!(utc_string(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc_string(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc_string(946_684_799), "1999-12-31T23:59:59Z");
        assert_eq!(utc_string(1_797_299_427), "2026-12-15T01:50:27Z");
    }
}
