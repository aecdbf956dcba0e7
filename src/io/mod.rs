//! Files: staged writes (temporary name, renamed when complete) and the CSV
//! formats.
//!
//! **Invariant:** a command either writes every one of its files or none;
//! a half-written file never carries the final name.

pub mod csv;
pub mod npy;

use anyhow::{Context, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A set of output files written under temporary names and renamed into
/// place by [`Staged::commit`]. Dropped without commit, it removes them.
pub struct Staged {
    dir: PathBuf,
    files: Vec<(PathBuf, PathBuf)>,
    created_dir: bool,
    committed: bool,
}

impl Staged {
    /// Prepares `dir` (created when missing). Fails, naming the path, when
    /// it cannot be created or written to.
    pub fn new(dir: &Path) -> Result<Self> {
        let created_dir = !dir.exists();
        fs::create_dir_all(dir)
            .with_context(|| format!("cannot create output directory {}", dir.display()))?;
        let probe = dir.join(format!(".tiresweep-probe-{}", std::process::id()));
        fs::write(&probe, b"")
            .with_context(|| format!("output directory {} is not writable", dir.display()))?;
        let _ = fs::remove_file(&probe);
        Ok(Self {
            dir: dir.to_path_buf(),
            files: Vec::new(),
            created_dir,
            committed: false,
        })
    }

    /// Final path of `name` in the output directory.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// A temporary path for `name`, to be renamed on commit. The caller
    /// writes it (for instance a plot backend).
    pub fn temp_path(&mut self, name: &str) -> PathBuf {
        let ext = Path::new(name)
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("tmp");
        let temp = self
            .dir
            .join(format!(".{name}.partial-{}.{ext}", std::process::id()));
        self.files.push((temp.clone(), self.dir.join(name)));
        temp
    }

    /// Writes `bytes` to `name` (under its temporary name).
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        let temp = self.temp_path(name);
        let mut f =
            fs::File::create(&temp).with_context(|| format!("cannot create {}", temp.display()))?;
        f.write_all(bytes)
            .with_context(|| format!("cannot write {}", temp.display()))?;
        f.sync_all().ok();
        Ok(())
    }

    /// Renames every staged file into place; returns the final paths.
    pub fn commit(mut self) -> Result<Vec<PathBuf>> {
        let mut done = Vec::new();
        for (temp, fin) in &self.files {
            fs::rename(temp, fin).with_context(|| {
                format!("cannot rename {} to {}", temp.display(), fin.display())
            })?;
            done.push(fin.clone());
        }
        self.committed = true;
        Ok(done)
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        for (temp, _) in &self.files {
            let _ = fs::remove_file(temp);
        }
        if self.created_dir {
            let _ = fs::remove_dir(&self.dir);
        }
    }
}
