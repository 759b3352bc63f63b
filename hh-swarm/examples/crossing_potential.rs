//! How many surfaces a straight bridging chain could reach on a layout at all, from the facade's
//! geometry alone: an estimate of how far `swarm-hh run --behaviours bridging` could go (issue
//! 10), not a simulation, to set beside what the swarm reaches.
//!
//! ```sh
//! cargo run --release -p hh-swarm --example crossing_potential -- gaps-obstacles 1 300 [landing_m]
//! ```
//!
//! The model. A chain crosses from surface A to surface B square to a gap along x or y, `w` wide,
//! where B lies across A's edge and the two share a span of that edge. A chain of `n` robots
//! (spacing `2 r + slot_gap_m`) stands on A behind its leader at the edge — the tail at worst
//! half over A's far side, where it does not fall, so A is at least `r + (n − 1)` spacings deep
//! along the crossing; it crosses gaps up to 0.58 m with 3 robots and 0.91 m with 4
//! (`BridgingParams::min_chain_length`'s figures); B is at least a body deep; and
//! at some point of the shared span the strip the chain sweeps (its width and 2 cm either side)
//! is clear of every obstacle's bounding box from the chain's tail to `landing_m` (default 0.7)
//! beyond the far edge, where the freed members drive off. The surfaces reachable by such
//! crossings from the largest one (where `run` starts the swarm) are counted, with chains of 3
//! alone and with chains of up to 4; and, over every pair of surfaces, how often obstacles
//! block such a crossing all along the shared span, and how much of the span is clear where
//! they do not. Anything a straight chain cannot do — turn round an
//! obstacle, cross askew, start from a surface shallower than the chain — is out; so is
//! everything that makes a real crossing fail (the time the chain takes to form, a landing on
//! an obstacle the leader cannot see). It is an estimate, not a bound: the swarm sometimes does
//! better (`gaps` seed 35: a chain of 3 over a 0.59 m gap).
//!
//! Seeds 1–300 (at 2ccdcc0): `gaps` 2.48 surfaces of 5 with chains of 3, 3.99 with chains of up
//! to 4, where bridging alone reaches 3.79 (more than this estimate on 40 seeds, fewer on 86);
//! `gaps-obstacles` 2.10 and 3.09, where bridging alone reaches 2.05. Of the 2,464 ways a chain
//! of up to 4 could cross between surfaces on those 300 facades (the same surfaces for both
//! layouts), obstacles block 1,056 all along on `gaps-obstacles`, and elsewhere leave a straight
//! corridor at 22 % of the span's positions: a leader stopping where its search meets the edge
//! finds one about one time in five.

use hh_swarm::robot::behaviours::BehaviourParams;
use hh_swarm::sim::body::RobotParams;
use hh_swarm::sim::facade::{Facade, Layout, Rect};

/// The widest gap a chain of 3, and of 4 or more, crosses, metres.
const WIDEST_GAP_M: [(usize, f64); 2] = [(3, 0.58), (4, 0.91)];

/// Clearance the chain's strip keeps from obstacles, metres.
const CLEARANCE_M: f64 = 0.02;

/// Step along the shared span at which the chain's line is tried, metres.
const SPAN_STEP_M: f64 = 0.05;

/// The chain's body and the model's reach.
struct Chain {
    radius_m: f64,
    spacing_m: f64,
    landing_m: f64,
}

impl Chain {
    /// Whether a chain of at most `longest` robots crosses from `a` to `b` (see the module
    /// docs).
    fn crosses(&self, facade: &Facade, a: &Rect, b: &Rect, longest: usize) -> bool {
        self.clear_fractions(facade, a, b, longest)
            .any(|fraction| fraction > 0.0)
    }

    /// For each way from `a` to `b` (along x or y, towards + or −) that is narrow and deep
    /// enough for a chain of at most `longest` robots, the fraction of the shared span's
    /// positions at which the chain's strip is clear of obstacles.
    fn clear_fractions<'a>(
        &'a self,
        facade: &'a Facade,
        a: &'a Rect,
        b: &'a Rect,
        longest: usize,
    ) -> impl Iterator<Item = f64> + 'a {
        [(0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)]
            .into_iter()
            .filter_map(move |(axis, towards)| {
                self.clear_fraction(facade, a, b, longest, axis, towards)
            })
    }

    fn clear_fraction(
        &self,
        facade: &Facade,
        a: &Rect,
        b: &Rect,
        longest: usize,
        axis: usize,
        towards: f64,
    ) -> Option<f64> {
        let (a_lo, a_hi) = extent(a, axis);
        let (b_lo, b_hi) = extent(b, axis);
        let (edge, gap_m) = if towards > 0.0 {
            (a_hi, b_lo - a_hi)
        } else {
            (a_lo, a_lo - b_hi)
        };
        let &(members, _) = WIDEST_GAP_M
            .iter()
            .find(|&&(n, widest)| n <= longest && gap_m > 0.0 && gap_m <= widest)?;
        // From the leader's front at the edge to the tail's centre, which may stand on the far
        // edge of A behind it (half over, it does not fall); and to the tail's back.
        let tail_m = self.radius_m + (members - 1) as f64 * self.spacing_m;
        let chain_m = tail_m + self.radius_m;
        if a_hi - a_lo < tail_m || b_hi - b_lo < 2.0 * self.radius_m {
            return None;
        }
        let (span_lo, span_hi) = {
            let (a_lo, a_hi) = extent(a, 1 - axis);
            let (b_lo, b_hi) = extent(b, 1 - axis);
            (
                a_lo.max(b_lo) + self.radius_m,
                a_hi.min(b_hi) - self.radius_m,
            )
        };
        let (from, to) = (
            edge - towards * chain_m,
            edge + towards * (gap_m + self.landing_m),
        );
        let along = (from.min(to), from.max(to));
        let half_width_m = self.radius_m + CLEARANCE_M;
        if span_hi < span_lo {
            return None;
        }
        let positions = ((span_hi - span_lo) / SPAN_STEP_M).floor() as usize + 1;
        let clear = (0..positions)
            .filter(|&k| {
                let line = span_lo + k as f64 * SPAN_STEP_M;
                let strip = corridor(axis, along, (line - half_width_m, line + half_width_m));
                !facade.any_obstacle_near(&strip, |o| o.bounds().overlaps(&strip))
            })
            .count();
        Some(clear as f64 / positions as f64)
    }

    /// How many surfaces chains of at most `longest` robots reach from `start`.
    fn reachable(&self, facade: &Facade, start: usize, longest: usize) -> usize {
        let surfaces = facade.surfaces();
        let mut reached = vec![false; surfaces.len()];
        reached[start] = true;
        let mut frontier = vec![start];
        while let Some(i) = frontier.pop() {
            for (j, surface) in surfaces.iter().enumerate() {
                if !reached[j] && self.crosses(facade, &surfaces[i], surface, longest) {
                    reached[j] = true;
                    frontier.push(j);
                }
            }
        }
        reached.iter().filter(|&&r| r).count()
    }
}

/// A rectangle's extent along `axis` (0: x, 1: y).
fn extent(r: &Rect, axis: usize) -> (f64, f64) {
    if axis == 0 {
        (r.x_min, r.x_max)
    } else {
        (r.y_min, r.y_max)
    }
}

/// The rectangle spanning `along` on `axis` and `across` on the other.
fn corridor(axis: usize, along: (f64, f64), across: (f64, f64)) -> Rect {
    if axis == 0 {
        Rect::new(along.0, across.0, along.1, across.1)
    } else {
        Rect::new(across.0, along.0, across.1, along.1)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let layout: Layout = args
        .first()
        .map_or("gaps-obstacles", String::as_str)
        .parse()?;
    let first: u64 = args.get(1).map_or(Ok(1), |s| s.parse())?;
    let count: u64 = args.get(2).map_or(Ok(20), |s| s.parse())?;
    let landing_m: f64 = args.get(3).map_or(Ok(0.7), |s| s.parse())?;
    let robot = RobotParams::default();
    let chain = Chain {
        radius_m: robot.radius_m,
        spacing_m: 2.0 * robot.radius_m + BehaviourParams::default().docking.slot_gap_m,
        landing_m,
    };
    let (mut threes, mut fours, mut seeds) = (0, 0, 0);
    // Over every pair of surfaces, the ways chains of up to 4 could cross: how many, how many
    // obstacles block all along, and the clear fraction of the others.
    let (mut ways, mut blocked, mut clear_sum) = (0, 0, 0.0);
    println!("seed chains_of_3 chains_of_up_to_4");
    for seed in first..first + count {
        let facade = layout.generate(seed)?;
        let start = facade.largest_surface();
        let (three, four) = (
            chain.reachable(&facade, start, 3),
            chain.reachable(&facade, start, 4),
        );
        println!("{seed} {three} {four}");
        let surfaces = facade.surfaces();
        for (a, b) in surfaces
            .iter()
            .flat_map(|a| surfaces.iter().map(move |b| (a, b)))
        {
            for fraction in chain.clear_fractions(&facade, a, b, 4) {
                ways += 1;
                if fraction > 0.0 {
                    clear_sum += fraction;
                } else {
                    blocked += 1;
                }
            }
        }
        (threes, fours, seeds) = (threes + three, fours + four, seeds + 1);
    }
    let mean = |sum: usize| sum as f64 / seeds.max(1) as f64;
    println!(
        "{layout}, seeds {first}-{}: surfaces a straight chain reaches, mean {:.2} (chains of 3) \
         and {:.2} (up to 4)",
        first + count - 1,
        mean(threes),
        mean(fours)
    );
    println!(
        "ways a chain of up to 4 could cross (narrow, deep enough): {ways}; blocked by obstacles \
         all along: {blocked}; elsewhere a straight corridor is clear at {:.0} % of the span",
        100.0 * clear_sum / (ways - blocked).max(1) as f64
    );
    Ok(())
}
