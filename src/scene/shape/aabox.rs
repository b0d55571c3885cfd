//! An axis-aligned box as six rectangles with outward or inward normals.

use super::{Orientation, Parallelogram};
use crate::scene::check;
use crate::scene::error::SceneResult;
use glam::DVec3;

/// The box `[min, max]`; its faces are [`Parallelogram`]s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisAlignedBox {
    min: DVec3,
    max: DVec3,
    orientation: Orientation,
}

impl AxisAlignedBox {
    pub fn new(min: DVec3, max: DVec3, orientation: Orientation) -> SceneResult<Self> {
        let min = check::finite_vector("box corner min", min)?;
        let max = check::finite_vector("box corner max", max)?;
        let size = max - min;
        check::length("box size x", size.x)?;
        check::length("box size y", size.y)?;
        check::length("box size z", size.z)?;
        let b = Self {
            min,
            max,
            orientation,
        };
        // Every face must be a parallelogram of finite area (a side of 1e308 overflows it).
        check::positive("box face area x·y", size.x * size.y)?;
        check::positive("box face area y·z", size.y * size.z)?;
        check::positive("box face area x·z", size.x * size.z)?;
        b.try_faces()?;
        Ok(b)
    }

    pub fn min(&self) -> DVec3 {
        self.min
    }
    pub fn max(&self) -> DVec3 {
        self.max
    }
    pub fn size(&self) -> DVec3 {
        self.max - self.min
    }
    pub fn orientation(&self) -> Orientation {
        self.orientation
    }

    /// The faces `−x, +x, −y, +y, −z, +z`, each with the box's orientation.
    pub fn faces(&self) -> [Parallelogram; 6] {
        self.try_faces()
            .expect("the faces were checked when the box was made")
    }

    fn try_faces(&self) -> SceneResult<[Parallelogram; 6]> {
        let s = self.size();
        let (ex, ey, ez) = (DVec3::X * s.x, DVec3::Y * s.y, DVec3::Z * s.z);
        let (lo, hi) = (self.min, self.max);
        let sign = self.orientation.sign();
        let face = |corner: DVec3, a: DVec3, b: DVec3, outward: DVec3| {
            let f = Parallelogram::new(corner, a, b)?;
            Ok(if f.normal().dot(outward) * sign > 0.0 {
                f
            } else {
                f.flipped()
            })
        };
        Ok([
            face(lo, ey, ez, -DVec3::X)?,
            face(hi, -ey, -ez, DVec3::X)?,
            face(lo, ex, ez, -DVec3::Y)?,
            face(hi, -ex, -ez, DVec3::Y)?,
            face(lo, ex, ey, -DVec3::Z)?,
            face(hi, -ex, -ey, DVec3::Z)?,
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shape::Shape;

    #[test]
    fn faces_cover_the_box_with_chosen_orientation() {
        let b = AxisAlignedBox::new(DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0), Orientation::Inward)
            .unwrap();
        let faces = b.faces();
        let area: f64 = faces.iter().map(|f| f.area()).sum();
        assert!((area - 2.0 * (2.0 + 3.0 + 6.0)).abs() < 1e-12);
        let centre = DVec3::new(0.5, 1.0, 1.5);
        for f in faces {
            let v = f.vertices();
            let mid = 0.25 * (v[0] + v[1] + v[2] + v[3]);
            assert!(f.normal().dot(centre - mid) > 0.0, "inward normal");
        }
        let e = AxisAlignedBox::new(DVec3::ZERO, DVec3::new(1.0, 0.0, 1.0), Orientation::Inward)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "box size y = 0 is outside [1e-100, 1e100] (a length whose square stays inside f64)"
        );
        // A side whose face area overflows is refused, not a panic (found by the suite fuzz).
        let e = AxisAlignedBox::new(
            DVec3::ZERO,
            DVec3::new(1e308, 2.0, 0.5),
            Orientation::Inward,
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "box size x = 1e308 is outside [1e-100, 1e100] (a length whose square stays inside f64)"
        );
    }
}
