//! One irradiance-cache record, as Radiance keeps it in memory and in the
//! ambient file (`ambient-file.md` §3–4).

use crate::{Color, Vec3};

/// A cached indirect irradiance with its gradients and validity radii.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientRecord {
    /// Where the hemisphere was sampled.
    pub pos: Vec3,
    /// Unit normal of the sampled hemisphere (unperturbed, oriented).
    pub normal: Vec3,
    /// Unit tangent axis u (direction of the smaller radius); v = n × u.
    pub u: Vec3,
    /// Ambient recursion level the value was computed at.
    pub level: u8,
    /// Estimated importance of the path, in (0, 1].
    pub weight: f64,
    /// Validity radii along u and v, rad[0] ≤ rad[1] (not scaled by -aa).
    pub radius: [f64; 2],
    /// Relative translational gradient along u and v (per unit distance).
    pub pos_gradient: [f64; 2],
    /// Relative rotational gradient about u and v (per radian).
    pub dir_gradient: [f64; 2],
    /// Occluder sectors (bit k: azimuth [kπ/16, (k+1)π/16) from u toward v).
    pub corral: u32,
    /// Indirect irradiance / π per channel.
    pub value: Color,
}

impl AmbientRecord {
    /// The second tangent axis v = n × u.
    pub fn v(&self) -> Vec3 {
        self.normal.cross(self.u)
    }
}
