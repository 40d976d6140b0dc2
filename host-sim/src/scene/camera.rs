//! The pinhole camera: view rays and their per-pixel steps as method.md section 1 defines
//! them (eq. 7 in world space), and the projection back to the raster.

use super::SceneError;
use glam::DVec3;

/// A pinhole camera. `right`, `up` and `forward` are orthonormal (right = forward x up), and
/// `z0` is the focal distance in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Raster width W in pixels.
    pub width: u32,
    /// Raster height H in pixels.
    pub height: u32,
    /// Eye position.
    pub eye: DVec3,
    /// World direction of +x in the raster (one pixel to the right).
    pub right: DVec3,
    /// World direction of +y in the raster (one pixel up).
    pub up: DVec3,
    /// Viewing direction.
    pub forward: DVec3,
    /// Focal distance in pixels.
    pub z0: f64,
}

impl Camera {
    /// A camera at `eye` looking at `target`, with `up` tilted into the image plane and
    /// `z0 = (height/2) / tan(fov_y/2)`. Errors on an empty raster, a field of view outside
    /// (0, 180) degrees, non-finite vectors, `target == eye` or `up` parallel to the view.
    pub fn look_at(
        width: u32,
        height: u32,
        fov_y_deg: f64,
        eye: DVec3,
        target: DVec3,
        up: DVec3,
    ) -> Result<Camera, SceneError> {
        if width == 0 || height == 0 {
            return Err(SceneError::invalid("camera", format!("raster {width}x{height} is empty")));
        }
        if !(fov_y_deg > 0.0 && fov_y_deg < 180.0) {
            return Err(SceneError::invalid("camera", format!("fov_y {fov_y_deg} degrees is not in (0, 180)")));
        }
        if !(eye.is_finite() && target.is_finite() && up.is_finite()) {
            return Err(SceneError::invalid("camera", "eye, target and up must be finite"));
        }
        let forward = (target - eye).normalize_or_zero();
        if forward == DVec3::ZERO {
            return Err(SceneError::invalid("camera", "target equals eye"));
        }
        let right = forward.cross(up).normalize_or_zero();
        if right == DVec3::ZERO {
            return Err(SceneError::invalid("camera", "up is zero or parallel to the view direction"));
        }
        Ok(Camera {
            width,
            height,
            eye,
            right,
            up: right.cross(forward),
            forward,
            z0: f64::from(height) / 2.0 / (fov_y_deg.to_radians() / 2.0).tan(),
        })
    }

    /// The unnormalised view ray of method.md section 1 in world space for raster position
    /// (px, py) (integer + 0.5 is a pixel centre): `x = px - W/2`, `y = H/2 - py`,
    /// `v = right x + up y + forward z0`. Per-pixel steps: dv/dx = right, dv/dy = up.
    pub fn view(&self, px: f64, py: f64) -> DVec3 {
        let x = px - f64::from(self.width) / 2.0;
        let y = f64::from(self.height) / 2.0 - py;
        self.right * x + self.up * y + self.forward * self.z0
    }

    /// The raster position (px, py) of `p` and its depth along `forward`; None unless the
    /// depth is positive. Inverse of [`Camera::view`]: `p = eye + s view(px, py)` projects to
    /// (px, py, s z0).
    pub fn project(&self, p: DVec3) -> Option<(f64, f64, f64)> {
        let d = p - self.eye;
        let depth = d.dot(self.forward);
        let s = self.z0 / depth;
        (depth > 0.0).then(|| {
            (
                d.dot(self.right) * s + f64::from(self.width) / 2.0,
                f64::from(self.height) / 2.0 - d.dot(self.up) * s,
                depth,
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::testing::close;

    #[test]
    fn camera_rays_and_projection() {
        let cam = Camera::look_at(200, 100, 90.0, DVec3::ZERO, -DVec3::Z, DVec3::Y).unwrap();
        assert!(close(cam.right, DVec3::X, 1e-15) && close(cam.up, DVec3::Y, 1e-15));
        assert!((cam.z0 - 50.0).abs() < 1e-12);
        assert!(close(cam.view(100.0, 50.0), DVec3::new(0.0, 0.0, -50.0), 1e-12));
        assert!(close(cam.view(100.5, 49.5), DVec3::new(0.5, 0.5, -50.0), 1e-12));
        let (px, py, depth) = cam.project(cam.eye + 3.0 * cam.view(10.25, 20.5)).unwrap();
        assert!((px - 10.25).abs() < 1e-9 && (py - 20.5).abs() < 1e-9);
        assert!((depth - 150.0).abs() < 1e-9);
        assert_eq!(cam.project(DVec3::new(0.0, 0.0, 1.0)), None);
        let bad = [
            Camera::look_at(0, 10, 45.0, DVec3::ZERO, DVec3::Z, DVec3::Y),
            Camera::look_at(10, 10, 180.0, DVec3::ZERO, DVec3::Z, DVec3::Y),
            Camera::look_at(10, 10, 45.0, DVec3::ZERO, DVec3::ZERO, DVec3::Y),
            Camera::look_at(10, 10, 45.0, DVec3::ZERO, DVec3::Y, DVec3::Y),
            Camera::look_at(10, 10, f64::NAN, DVec3::ZERO, DVec3::Z, DVec3::Y),
        ];
        assert!(bad.iter().all(Result::is_err));
    }
}
