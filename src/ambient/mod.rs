//! The irradiance cache: records of indirect irradiance with their
//! gradients (Ward & Heckbert 1992), how they are computed, stored,
//! interpolated and shared.

pub mod record;

pub use record::AmbientRecord;
