//! Neighbour bearings a batch at a time: the same arithmetic as [`crate::sim::angle::atan2`], bit
//! for bit, written without branches (each reduction computed and selected), so the signs of a
//! swarm's offsets, which are as good as random, cost no mispredicted branches and the loop over
//! a robot's neighbours vectorises.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use crate::sim::angle::atan_small;

/// `crate::sim::angle::atan2(y, x)` without branches.
#[inline(always)]
fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    let a = num / den;
    let big = a > 0.66;
    let reduced = (a - 1.0) / (a + 1.0);
    let s = atan_small(if big { reduced } else { a });
    let u = if big { FRAC_PI_4 + s } else { s };
    let r = if swap { FRAC_PI_2 - u } else { u };
    let r = if x < 0.0 { PI - r } else { r };
    let r = if y < 0.0 { -r } else { r };
    if ax == 0.0 && ay == 0.0 { 0.0 } else { r }
}

/// `out[k] = atan2(ys[k], xs[k])` for every `k`.
pub(crate) fn atan2_batch(ys: &[f64], xs: &[f64], out: &mut [f64]) {
    for ((o, &y), &x) in out.iter_mut().zip(ys).zip(xs) {
        *o = atan2(y, x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batch_is_bit_identical_to_the_scalar_atan2() {
        let mut s: u64 = 99;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut ys = vec![
            0.0, -0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 1.0, 1.0, -2.0, 0.66, -0.66,
        ];
        let mut xs = vec![
            0.0, 0.0, -0.0, 0.0, 0.0, 1.0, -1.0, 1.0, -1.0, -2.0, 1.0, -1.0,
        ];
        for k in 0..200_000 {
            let scale = [1e-9, 1e-3, 1.0, 3.0, 1e6][k % 5];
            ys.push(next() * scale);
            xs.push(next() * scale);
        }
        let mut out = vec![0.0; ys.len()];
        atan2_batch(&ys, &xs, &mut out);
        for ((&y, &x), &o) in ys.iter().zip(&xs).zip(&out) {
            assert_eq!(
                o.to_bits(),
                crate::sim::angle::atan2(y, x).to_bits(),
                "atan2({y}, {x})"
            );
        }
    }
}
