//! Angles: headings and bearings wrapped to (−π, π], and a fast two-argument arctangent for
//! them (libm's correctly rounded `atan2`
//! was the largest single cost of sensing). Cephes' rational approximation of `atan` on
//! [0, 0.66] with the usual reductions; agrees with `f64::atan2` to a few ulps.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// `atan(x)` for 0 ≤ x ≤ 0.66 (Cephes `atan.c`, P/Q of degree 4/5).
#[inline(always)]
fn atan_small(x: f64) -> f64 {
    const P: [f64; 5] = [
        -8.750_608_600_031_904e-1,
        -1.615_753_718_733_365e1,
        -7.500_855_792_314_705e1,
        -1.228_866_684_490_136e2,
        -6.485_021_904_942_025e1,
    ];
    const Q: [f64; 5] = [
        2.485_846_490_142_306e1,
        1.650_270_098_316_988_5e2,
        4.328_810_604_912_903e2,
        4.853_903_996_359_137e2,
        1.945_506_571_482_614e2,
    ];
    let z = x * x;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    x + x * z * p / q
}

/// `atan(a)` for 0 ≤ a ≤ 1.
fn atan_unit(a: f64) -> f64 {
    if a > 0.66 {
        FRAC_PI_4 + atan_small((a - 1.0) / (a + 1.0))
    } else {
        atan_small(a)
    }
}

/// The angle of (x, y) from +x, radians in (−π, π]; 0 for the origin.
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    let mut r = if ay <= ax {
        atan_unit(ay / ax)
    } else {
        FRAC_PI_2 - atan_unit(ax / ay)
    };
    if x < 0.0 {
        r = PI - r;
    }
    if y < 0.0 { -r } else { r }
}

/// An angle wrapped to (−π, π].
pub fn wrap_angle(angle: f64) -> f64 {
    let wrapped = angle.rem_euclid(2.0 * PI);
    if wrapped > PI {
        wrapped - 2.0 * PI
    } else {
        wrapped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_libm_atan2_everywhere() {
        let mut worst: f64 = 0.0;
        for i in 0..400 {
            for j in 0..400 {
                let x = (i as f64 - 199.5) * 0.037;
                let y = (j as f64 - 199.5) * 0.029;
                worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
            }
        }
        for (y, x) in [
            (1.0, 1.0),
            (0.66, 1.0),
            (1e-12, 1.0),
            (1.0, 1e-12),
            (0.0, -1.0),
            (-1.0, 0.0),
        ] {
            worst = worst.max((atan2(y, x) - f64::atan2(y, x)).abs());
        }
        assert!(worst < 1e-15, "worst error {worst}");
        assert_eq!(atan2(0.0, -2.0), PI);
        assert_eq!(atan2(0.0, 0.0), 0.0);
    }

    #[test]
    fn wrap_angle_maps_into_minus_pi_pi() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-12);
    }
}
