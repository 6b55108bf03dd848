//! The rendering parameters shared by rtrace and rpict (`rtrace-rpict-cli.md` §2.2).

use crate::Color;

/// Which list `-ae/-ai/-aE/-aI` (or `-te/-ti`) is building.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum ModifierList {
    #[default]
    None,
    Exclude(Vec<String>),
    Include(Vec<String>),
}

/// Every option that changes what a ray returns.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// `-i`: irradiance instead of radiance for the final result.
    pub irradiance: bool,
    /// `-u`: uncorrelated random sampling.
    pub uncorrelated: bool,
    /// `-bv`: back faces visible.
    pub backface_visible: bool,
    /// `-dt`, `-dc`, `-dj`, `-ds`: direct threshold, certainty, jitter, sampling ratio.
    pub direct_threshold: f64,
    pub direct_certainty: f64,
    pub direct_jitter: f64,
    pub source_subdivision: f64,
    /// `-dr`, `-dp`: virtual-source relays and pretest density.
    pub direct_relays: i32,
    pub virtual_pretest_density: i32,
    /// `-dv`: light sources visible to view rays.
    pub direct_visibility: bool,
    /// `-ss`, `-st`: specular sampling and threshold.
    pub specular_sampling: f64,
    pub specular_threshold: f64,
    /// `-av`, `-aw`: ambient value and its weight.
    pub ambient_value: Color,
    pub ambient_value_weight: i32,
    /// `-ab`, `-aa`, `-ar`, `-ad`, `-as`.
    pub ambient_bounces: i32,
    pub ambient_accuracy: f64,
    pub ambient_resolution: i32,
    pub ambient_divisions: i32,
    pub ambient_super_samples: i32,
    /// `-af`.
    pub ambient_file: Option<String>,
    /// `-ae/-ai/-aE/-aI`.
    pub ambient_modifiers: ModifierList,
    /// `-me`, `-ma`, `-mg`, `-ms`: mist.
    pub mist_extinction: Color,
    pub mist_albedo: Color,
    pub mist_eccentricity: f64,
    pub mist_sampling_distance: f64,
    /// `-lr`, `-lw`: reflection limit (≤ 0: Russian roulette) and minimum weight.
    pub limit_reflection: i32,
    pub limit_weight: f64,
    /// `-am`: fixed maximum photon search radius (0: adaptive).
    pub photon_max_radius: f64,
    /// `-ap file [bwidth1 [bwidth2]]`, in order.
    pub photon_maps: Vec<crate::pmap::maps::PmapParam>,
    /// mkpmap: the scene is prepared for photon tracing (no virtual sources).
    pub photon_tracing: bool,
    /// `--no-gradients`: interpolate cached ambient values without their
    /// gradient terms (same records, placement and radii).
    pub no_gradients: bool,
}

impl RenderOptions {
    /// rtrace's 6.0a defaults.
    pub fn rtrace_defaults() -> RenderOptions {
        RenderOptions {
            irradiance: false,
            uncorrelated: true,
            backface_visible: true,
            direct_threshold: 0.03,
            direct_certainty: 0.75,
            direct_jitter: 0.0,
            source_subdivision: 0.2,
            direct_relays: 2,
            virtual_pretest_density: 512,
            direct_visibility: true,
            specular_sampling: 1.0,
            specular_threshold: 0.15,
            ambient_value: Color::ZERO,
            ambient_value_weight: 0,
            ambient_bounces: 0,
            ambient_accuracy: 0.1,
            ambient_resolution: 256,
            ambient_divisions: 1024,
            ambient_super_samples: 512,
            ambient_file: None,
            ambient_modifiers: ModifierList::None,
            mist_extinction: Color::ZERO,
            mist_albedo: Color::ZERO,
            mist_eccentricity: 0.0,
            mist_sampling_distance: 0.0,
            limit_reflection: -10,
            limit_weight: 1e-4,
            photon_max_radius: 0.0,
            photon_maps: Vec::new(),
            photon_tracing: false,
            no_gradients: false,
        }
    }

    /// rpict's 6.0a defaults.
    pub fn rpict_defaults() -> RenderOptions {
        RenderOptions {
            uncorrelated: false,
            direct_threshold: 0.05,
            direct_certainty: 0.5,
            source_subdivision: 0.25,
            direct_relays: 1,
            ambient_accuracy: 0.2,
            ambient_resolution: 64,
            ambient_divisions: 512,
            ambient_super_samples: 128,
            limit_reflection: 7,
            ..RenderOptions::rtrace_defaults()
        }
    }
}
