//! The sines and cosines of the samplers' angles, without the platform `sin_cos`'s general
//! range reduction: an angle within `±π/4` goes to the polynomial kernels alone (libm's,
//! from FreeBSD's msun, within 1 ulp), and an angle of `2πu` is reduced exactly in `u`.

use std::f64::consts::FRAC_PI_2;

/// `(sin φ, cos φ)` for `|φ| ≤ π/4`, where libm's `sincos` is its kernels alone.
#[inline]
pub fn sin_cos_octant(phi: f64) -> (f64, f64) {
    libm::sincos(phi)
}

/// `(sin 2πu, cos 2πu)`: with the quadrant `q = round(4u)`, `2πu = q π/2 + r` where
/// `r = (4u − q) π/2` lies in `[−π/4, π/4]` (`4u − q` is exact), so the kernels of `r`
/// and a quarter-turn rotation give it.
#[inline]
pub fn sin_cos_turns(u: f64) -> (f64, f64) {
    let q = (4.0 * u).round();
    let (s, c) = sin_cos_octant((4.0 * u - q) * FRAC_PI_2);
    match (q as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_4, TAU};

    /// Ulps between `a` and `b` (of the same sign or near zero), for the comparison with
    /// the platform's `sin_cos`, correctly rounded or nearly so.
    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / f64::EPSILON / a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
    }

    #[test]
    fn the_octant_kernel_is_within_an_ulp_of_sin_cos() {
        for i in 0..=20_000 {
            let phi = FRAC_PI_4 * (2.0 * i as f64 / 20_000.0 - 1.0);
            let ((s, c), (s0, c0)) = (sin_cos_octant(phi), phi.sin_cos());
            assert!(ulps(c, c0) <= 1.0, "cos {phi}: {c} vs {c0}");
            // Near φ = 0, sin φ is tiny: compare against the larger of it and 2⁻⁵⁰.
            assert!(
                (s - s0).abs() <= 2.0 * f64::EPSILON * s0.abs().max(1e-15),
                "sin {phi}: {s} vs {s0}"
            );
        }
    }

    #[test]
    fn turns_agree_with_sin_cos_of_two_pi_u_to_a_few_ulps_of_one() {
        for i in 0..=40_000 {
            let u = i as f64 / 40_000.0;
            let (s, c) = sin_cos_turns(u);
            let (s0, c0) = (TAU * u).sin_cos();
            // 2πu itself is rounded (half an ulp of up to 2π), so agreement is to a few
            // ulps of 1, not of each value.
            assert!(
                (s - s0).abs() <= 4.0 * f64::EPSILON,
                "sin 2π·{u}: {s} vs {s0}"
            );
            assert!(
                (c - c0).abs() <= 4.0 * f64::EPSILON,
                "cos 2π·{u}: {c} vs {c0}"
            );
            assert!((s * s + c * c - 1.0).abs() <= 4.0 * f64::EPSILON);
        }
        // The quarter turns are exact.
        assert_eq!(sin_cos_turns(0.0), (0.0, 1.0));
        assert_eq!(sin_cos_turns(0.25), (1.0, -0.0));
        assert_eq!(sin_cos_turns(0.5), (-0.0, -1.0));
        assert_eq!(sin_cos_turns(0.75), (-1.0, 0.0));
        assert!(sin_cos_turns(f64::NAN).0.is_nan());
    }
}
