//! Renderers: the ray tree, shading dispatch, direct lighting.

pub mod clip;
pub mod direct;
pub mod medium;
pub mod options;
pub mod random;
pub mod ray;
pub mod ray_count;
pub mod record;
pub mod renderer;
pub mod scene;
pub mod shadow_cache;
pub mod trace;
pub mod virtual_sources;
pub mod volumes;

pub use options::RenderOptions;
pub use record::{RayRecord, RayTracer, Request, TracedRay};
pub use renderer::{open_tracer, Renderer};
