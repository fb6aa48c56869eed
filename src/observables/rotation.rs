//! The arena's rigid-rotation zero mode: a frictionless circular arena exerts no torque, so a
//! packing can turn as a whole at no cost. Comparisons between two states are made in the
//! frame that best matches them.

use crate::geometry::Vec2;

/// The angle θ of the rigid rotation about the origin that best maps `from` onto `to` in the
/// least-squares sense (2D Kabsch): `θ = atan2(Σ from × to, Σ from · to)`.
pub fn best_fit_angle(from: &[Vec2], to: &[Vec2]) -> f64 {
    let (mut cross, mut dot) = (0.0, 0.0);
    for (a, b) in from.iter().zip(to) {
        cross += a.x * b.y - a.y * b.x;
        dot += a.dot(b);
    }
    cross.atan2(dot)
}

/// `x` rotated by `theta` about the origin.
pub fn rotate(x: Vec2, theta: f64) -> Vec2 {
    let (s, c) = theta.sin_cos();
    Vec2::new(c * x.x - s * x.y, s * x.x + c * x.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_rotation() {
        let a: Vec<Vec2> = (0..10)
            .map(|i| Vec2::new(i as f64, (i * i) as f64 * 0.1))
            .collect();
        let b: Vec<Vec2> = a.iter().map(|&x| rotate(x, 0.3)).collect();
        assert!((best_fit_angle(&a, &b) - 0.3).abs() < 1e-14);
    }
}
