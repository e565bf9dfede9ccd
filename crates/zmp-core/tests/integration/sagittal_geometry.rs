//! The sagittal-plane vector (`zmp_core::Sagittal`) as the geometry the kinematics needs: the
//! pitch rotation is a rotation (length kept, angles add, +z turned toward +x), the cross
//! product is the signed area, and `turned_by` is the velocity of a point on a turning link
//! (its moment `r × v` is `|r|² omega`, the point-mass angular momentum).

use zmp_core::Sagittal;

/// Sample vectors with both components non-zero and of different sizes.
const VECTORS: [(f64, f64); 4] = [(0.3, 0.7), (-1.2, 0.4), (0.05, -2.0), (-0.6, -0.9)];

/// `R(theta)` keeps lengths, `R(a) R(b) = R(a + b)`, and `R(theta) (0, 1) = (sin, cos)`,
/// `R(theta) (1, 0) = (cos, -sin)` (a positive pitch tilts +z toward +x).
#[test]
fn rotation_is_a_rotation_about_plus_y() {
    for theta in [0.3_f64, -1.1, 2.4] {
        let (s, c) = theta.sin_cos();
        let up = Sagittal::new(0.0, 1.0).rotated(s, c);
        assert!((up.x - s).abs() < 1e-15 && (up.z - c).abs() < 1e-15);
        let fwd = Sagittal::new(1.0, 0.0).rotated(s, c);
        assert!((fwd.x - c).abs() < 1e-15 && (fwd.z + s).abs() < 1e-15);
        for (x, z) in VECTORS {
            let v = Sagittal::new(x, z);
            let r = v.rotated(s, c);
            assert!((r.norm_squared() - (x * x + z * z)).abs() < 1e-14);
            let (s2, c2) = (0.7_f64).sin_cos();
            let (s3, c3) = (theta + 0.7).sin_cos();
            let twice = r.rotated(s2, c2);
            let once = v.rotated(s3, c3);
            assert!(
                (twice - once).norm_squared() < 1e-28,
                "{twice:?} vs {once:?}"
            );
        }
    }
}

/// `a × b` is `|a| |b| sin(angle from b to a)` about +y: antisymmetric, zero for parallel
/// vectors, bilinear; and `r × (omega × r) = omega |r|²`.
#[test]
fn cross_and_turning_velocity() {
    for (x, z) in VECTORS {
        let a = Sagittal::new(x, z);
        assert_eq!(a.norm_squared(), x * x + z * z);
        assert!(a.cross(a * 2.5).abs() < 1e-15);
        for (u, w) in VECTORS {
            let b = Sagittal::new(u, w);
            assert_eq!(a.cross(b), -b.cross(a));
            let area = z * u - x * w;
            assert!((a.cross(b) - area).abs() < 1e-15);
            assert!(((a + b).cross(b) - a.cross(b)).abs() < 1e-14);
            assert!(((a - b).cross(a) + b.cross(a)).abs() < 1e-14);
        }
        for omega in [1.5, -0.4] {
            let v = a.turned_by(omega);
            assert!((a.cross(v) - omega * a.norm_squared()).abs() < 1e-14);
            assert!(
                (v.x * a.x + v.z * a.z).abs() < 1e-15,
                "v is perpendicular to r"
            );
        }
    }
}

/// Scaling and division are componentwise (`v / s` undoes `v * s`), negation is `0 - v`,
/// the assigning forms equal the plain ones, and `is_finite` needs *both* components finite.
#[test]
fn arithmetic_and_finiteness() {
    for (x, z) in VECTORS {
        let v = Sagittal::new(x, z);
        let w = Sagittal::new(z, -x);
        let back = (v * 3.0) / 3.0;
        assert!((back - v).norm_squared() < 1e-30);
        assert_eq!(v / 4.0, Sagittal::new(x / 4.0, z / 4.0));
        assert_eq!(-v, Sagittal::zeros() - v);
        let mut a = v;
        a += w;
        assert_eq!(a, v + w);
        a -= v;
        assert_eq!(a, v + w - v);
        assert!(v.is_finite());
    }
    for bad in [f64::NAN, f64::INFINITY] {
        assert!(!Sagittal::new(bad, 1.0).is_finite());
        assert!(!Sagittal::new(1.0, bad).is_finite());
    }
}
