//! One integration-test binary (link times with wgpu are long).

mod common;

mod cli;
mod cpu;
mod exact;
mod exact_lanes;
mod fit;
mod fit_profile;
mod fuzz;
mod gpu;
mod identify;
mod identify_layout;
mod infinite;
mod layering;
mod loaded;
mod map;
mod measured;
mod measured_cli;
mod params;
mod plate;
mod python;
mod reliability;
mod ring;
mod rolling;
mod transient;
mod uff;
