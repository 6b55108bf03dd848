//! A reimplementation of the Radiance lighting-simulation toolchain.
//!
//! The library holds everything; the binaries under `bin/` parse their
//! command lines and call it.

pub mod accel;
pub mod ambient;
pub mod bsdf;
pub mod checkbsdf;
pub mod cal;
pub mod color;
pub mod error;
pub mod generators;
pub mod getinfo;
pub mod geometry;
pub mod io;
pub mod light;
pub mod lookamb;
pub mod mesh;
pub mod mgf;
pub mod mgf2rad;
pub mod mkpmap;
pub mod material;
pub mod obj2mesh;
pub mod obj2rad;
pub mod oconv;
pub mod options;
pub mod pattern;
pub mod pkgbsdf;
pub mod pmap;
pub mod random;
pub mod render;
pub mod rpict;
pub mod rtrace;
pub mod scene;
pub mod view;
pub mod wavefront;

/// Radiance's geometric tolerance (`FTINY` in double-precision builds).
pub const FTINY: f64 = 1e-6;

/// The version string our tools report, as Radiance's `-version` does.
pub const VERSION: &str = "RADIANCE 6.0a";

pub use color::Color;
pub use error::{Error, Result};

/// Double-precision vectors, as Radiance's `FVECT`.
pub type Vec3 = glam::DVec3;
