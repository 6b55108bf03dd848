//! Renderers: the ray tree, shading dispatch, direct lighting.

pub mod options;
pub mod record;

pub use options::RenderOptions;
pub use record::{RayRecord, RayTracer, Request, TracedRay};
