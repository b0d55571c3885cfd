//! Orthonormal frames built from a unit normal.
//!
//! Duff, Burgess, Christensen, Hery, Kensler, Liani, Villemin, "Building an Orthonormal
//! Basis, Revisited", JCGT 6(1), 2017: branch-free except for the sign of `n.z`, and
//! accurate to machine precision for every unit `n` (Frisvad's 2012 basis is not, near
//! `n.z = −1`).

use glam::DVec3;

/// A right-handed orthonormal frame `(s, t, n)`: local `z` is `n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub s: DVec3,
    pub t: DVec3,
    pub n: DVec3,
}

impl Frame {
    /// The frame of Duff et al. (2017, listing 3) around the unit vector `n`.
    #[inline]
    pub fn from_normal(n: DVec3) -> Self {
        let sign = 1.0_f64.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let s = DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let t = DVec3::new(b, sign + n.y * n.y * a, -n.y);
        Self { s, t, n }
    }

    /// World coordinates of the local vector `v` (`v.z` along `n`).
    #[inline]
    pub fn to_world(&self, v: DVec3) -> DVec3 {
        v.x * self.s + v.y * self.t + v.z * self.n
    }

    /// Local coordinates of the world vector `v`.
    #[inline]
    pub fn to_local(&self, v: DVec3) -> DVec3 {
        DVec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn check_orthonormal(n: DVec3) {
        let f = Frame::from_normal(n);
        for (a, b) in [(f.s, f.t), (f.s, f.n), (f.t, f.n)] {
            assert!(a.dot(b).abs() < 1e-14, "not orthogonal for n = {n}");
        }
        for v in [f.s, f.t, f.n] {
            assert!((v.length() - 1.0).abs() < 1e-14, "not unit for n = {n}");
        }
        assert!(
            (f.s.cross(f.t) - f.n).length() < 1e-14,
            "not right-handed for n = {n}"
        );
    }

    #[test]
    fn axis_and_near_pole_normals() {
        for n in [
            DVec3::Z,
            -DVec3::Z,
            DVec3::X,
            -DVec3::Y,
            DVec3::new(1e-9, 0.0, -1.0).normalize(),
            DVec3::new(0.0, -1e-12, -1.0).normalize(),
        ] {
            check_orthonormal(n);
        }
    }

    proptest! {
        #[test]
        fn any_unit_normal(x in -1.0..1.0f64, y in -1.0..1.0f64, z in -1.0..1.0f64) {
            let v = DVec3::new(x, y, z);
            prop_assume!(v.length() > 1e-3);
            check_orthonormal(v.normalize());
        }
    }
}
