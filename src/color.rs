//! RGB colour as Radiance computes it, and its photopic brightness.

/// An RGB radiance or coefficient triple.
pub type Color = glam::DVec3;

pub const BLACK: Color = Color::ZERO;
pub const WHITE: Color = Color::ONE;

/// Radiance's photopic brightness weights (`bright()` in color.h).
pub const LUMINOUS_WEIGHTS: [f64; 3] = [0.265074126, 0.670114631, 0.064811243];

/// Luminous efficacy of white light in Radiance, lm/W.
pub const WHITE_EFFICACY: f64 = 179.0;

/// Photopic brightness `pb(c)`.
pub fn bright(c: Color) -> f64 {
    LUMINOUS_WEIGHTS[0] * c.x + LUMINOUS_WEIGHTS[1] * c.y + LUMINOUS_WEIGHTS[2] * c.z
}

/// Largest channel, used for ray weights and "non-zero" tests.
pub fn max_channel(c: Color) -> f64 {
    c.x.max(c.y).max(c.z)
}

/// Mean of the channels (`colval` average in Radiance's shadow tests).
pub fn mean(c: Color) -> f64 {
    (c.x + c.y + c.z) / 3.0
}
