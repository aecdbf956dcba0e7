//! tiresweep: radial mobility of a car tire from a 2D ring and a 3D
//! orthotropic plate model, by modal expansion, on the CPU (f64 reference)
//! and the GPU.
//!
//! Data flows one way: parameters ([`params`]) → model ([`model`]) → modal
//! set ([`modal`]) → backend ([`sweep`]) → response → writers ([`io`],
//! [`plot`]).

pub mod budget;
pub mod cancel;
#[cfg(feature = "cli")]
pub mod cli;
pub mod error;
pub mod fit;
pub mod grid;
pub mod identify;
pub mod io;
pub mod lanes;
pub mod loaded;
pub mod map;
pub mod modal;
pub mod model;
pub mod modes;
pub mod params;
pub mod plot;
pub mod problem;
pub mod sweep;
pub mod transient;
pub mod truncation;
pub mod verify;
