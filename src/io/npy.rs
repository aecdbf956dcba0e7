//! `.npy` arrays (complex128 or float64) streamed row by row under a staged
//! temporary name, so that a map larger than memory is never held whole.

use super::Staged;
use anyhow::{Context, Result};
use std::io::BufWriter;

/// A `.npy` file being written, element by element in C order.
pub struct NpyOut<T: npyz::AutoSerialize> {
    w: npyz::NpyWriter<T, BufWriter<std::fs::File>>,
    name: String,
}

impl<T: npyz::AutoSerialize> NpyOut<T> {
    /// Creates `name` of `shape` in `out` (under its temporary name).
    pub fn create(out: &mut Staged, name: &str, shape: &[u64]) -> Result<Self> {
        let path = out.temp_path(name)?;
        let f = std::fs::File::create(&path)
            .with_context(|| format!("cannot create {}", path.display()))?;
        use npyz::WriterBuilder;
        let w = npyz::WriteOptions::new()
            .default_dtype()
            .shape(shape)
            .writer(BufWriter::new(f))
            .begin_nd()
            .with_context(|| format!("cannot write {name}"))?;
        Ok(Self {
            w,
            name: name.to_string(),
        })
    }

    /// Appends every element of `v`.
    pub fn push_all(&mut self, v: &[T]) -> Result<()> {
        for x in v {
            self.w
                .push(x)
                .with_context(|| format!("cannot write {}", self.name))?;
        }
        Ok(())
    }

    /// Completes the file (the element count must match the shape).
    pub fn finish(self) -> Result<()> {
        let name = self.name;
        self.w
            .finish()
            .with_context(|| format!("cannot write {name}"))?;
        Ok(())
    }
}

/// Writes a one-dimensional float64 array.
pub fn write_vec(out: &mut Staged, name: &str, v: &[f64]) -> Result<()> {
    let mut n = NpyOut::<f64>::create(out, name, &[v.len() as u64])?;
    n.push_all(v)?;
    n.finish()
}
