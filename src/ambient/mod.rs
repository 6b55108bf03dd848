//! The irradiance cache: records of indirect irradiance with their
//! gradients (Ward & Heckbert 1992), how they are computed, stored,
//! interpolated and shared.

pub mod cache;
pub mod compute;
pub mod gradient;
pub mod interpolate;
pub mod record;
pub mod sample;

pub use cache::AmbientCache;
pub use record::AmbientRecord;
