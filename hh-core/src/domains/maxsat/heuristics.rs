//! The heuristic repository: flip rules, each run a few times per iteration.

use rand::{Rng, RngExt};

use super::solution::{Literal, Solution};
use crate::Heuristic;

/// Chooses the next variable to flip, or `None` when every clause is satisfied.
pub trait FlipRule {
    /// The rule's name, which is its heuristic's.
    fn name(&self) -> &str;
    /// The variable to flip next in `s`.
    fn pick(&mut self, s: &Solution, rng: &mut dyn Rng) -> Option<usize>;
}

/// A flip rule as a low-level heuristic: one `apply` makes `per_iteration` flips.
pub struct Flips<R> {
    /// The flip rule.
    pub rule: R,
    /// Flips per `apply` (per iteration of the hyper-heuristic).
    pub per_iteration: usize,
}

impl<R: FlipRule> Heuristic<Solution> for Flips<R> {
    fn name(&self) -> &str {
        self.rule.name()
    }

    fn apply(&mut self, s: &mut Solution, rng: &mut dyn Rng) {
        for _ in 0..self.per_iteration {
            match self.rule.pick(s, rng) {
                Some(var) => s.flip(var),
                None => return,
            }
        }
    }
}

/// The candidate with the highest key; ties broken uniformly at random (reservoir).
fn best_by<K: PartialOrd>(
    candidates: impl Iterator<Item = usize>,
    mut key: impl FnMut(usize) -> K,
    rng: &mut dyn Rng,
) -> Option<usize> {
    let mut best: Option<(usize, K)> = None;
    let mut ties = 0;
    for c in candidates {
        let k = key(c);
        match &best {
            Some((_, b)) if k < *b => {}
            Some((_, b)) if k == *b => {
                ties += 1;
                if rng.random_range(0..ties) == 0 {
                    best = Some((c, k));
                }
            }
            _ => {
                ties = 1;
                best = Some((c, k));
            }
        }
    }
    best.map(|(c, _)| c)
}

fn vars(clause: &[Literal]) -> impl Iterator<Item = usize> + '_ {
    clause.iter().map(|l| l.var as usize)
}

/// Flip a uniformly random variable: pure diversification.
pub struct RandomWalk;

impl FlipRule for RandomWalk {
    fn name(&self) -> &str {
        "random-walk"
    }

    fn pick(&mut self, s: &Solution, rng: &mut dyn Rng) -> Option<usize> {
        (s.unsat_count() > 0).then(|| rng.random_range(0..s.formula().variables()))
    }
}

/// GSAT: flip the variable with the best gain (make − break) over the whole formula.
pub struct Gsat;

impl FlipRule for Gsat {
    fn name(&self) -> &str {
        "gsat"
    }

    fn pick(&mut self, s: &Solution, rng: &mut dyn Rng) -> Option<usize> {
        if s.unsat_count() == 0 {
            return None;
        }
        best_by(0..s.formula().variables(), |v| s.gain(v), rng)
    }
}

/// WalkSAT (SKC): in a random unsatisfied clause, flip a variable that breaks nothing if
/// there is one; otherwise, with probability `noise` a random variable of the clause, else
/// one with the fewest breaks.
pub struct WalkSat {
    /// The probability of a random flip in the clause when every flip breaks something.
    pub noise: f64,
}

impl FlipRule for WalkSat {
    fn name(&self) -> &str {
        "walksat"
    }

    fn pick(&mut self, s: &Solution, rng: &mut dyn Rng) -> Option<usize> {
        let clause = s.random_unsat_clause(rng)?;
        let fewest = best_by(vars(clause), |v| std::cmp::Reverse(s.break_count(v)), rng)?;
        if s.break_count(fewest) > 0 && rng.random_bool(self.noise) {
            Some(clause[rng.random_range(0..clause.len())].var as usize)
        } else {
            Some(fewest)
        }
    }
}

/// Novelty (McAllester et al.): in a random unsatisfied clause, rank the variables by gain
/// (older flips first among equals); flip the best unless it is the clause's most recently
/// flipped variable, in which case flip the second best with probability `noise`.
pub struct Novelty {
    /// The probability of flipping the second best when the best is the newest flip.
    pub noise: f64,
}

impl FlipRule for Novelty {
    fn name(&self) -> &str {
        "novelty"
    }

    fn pick(&mut self, s: &Solution, rng: &mut dyn Rng) -> Option<usize> {
        let clause = s.random_unsat_clause(rng)?;
        let rank = |v: usize| (s.gain(v), std::cmp::Reverse(s.last_flip(v)));
        let best = best_by(vars(clause), rank, rng)?;
        let newest = vars(clause).max_by_key(|&v| s.last_flip(v))?;
        let best_is_newest = best == newest && s.last_flip(best) > 0;
        if !best_is_newest || clause.len() == 1 || !rng.random_bool(self.noise) {
            return Some(best);
        }
        best_by(vars(clause).filter(|&v| v != best), rank, rng)
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use std::sync::Arc;

    use super::super::cnf::{Cnf, random_ksat};
    use super::super::solution::Formula;
    use super::*;

    fn rules() -> Vec<Box<dyn FlipRule>> {
        vec![
            Box::new(RandomWalk),
            Box::new(Gsat),
            Box::new(WalkSat { noise: 0.5 }),
            Box::new(Novelty { noise: 0.5 }),
        ]
    }

    #[test]
    fn gsat_flips_a_best_gain_variable_and_local_rules_stay_in_unsat_clauses() {
        let formula = Arc::new(Formula::new(&random_ksat(40, 180, 3, 1)));
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut s = Solution::random(Arc::clone(&formula), &mut rng);
        let mut rules = rules();
        for round in 0..300 {
            if s.unsat_count() == 0 {
                break;
            }
            let rule = &mut rules[round % 4];
            let var = rule.pick(&s, &mut rng).expect("a clause is unsatisfied");
            let best_gain = (0..formula.variables()).map(|v| s.gain(v)).max();
            match rule.name() {
                "gsat" => assert_eq!(Some(s.gain(var)), best_gain),
                "walksat" | "novelty" => assert!(
                    (0..formula.clauses()).any(|c| formula
                        .clause(c)
                        .iter()
                        .any(|l| { l.var as usize == var })
                        && s.is_unsat(c)),
                    "{} flipped {var}, which is in no unsatisfied clause",
                    rule.name()
                ),
                _ => {}
            }
            s.flip(var);
        }
    }

    #[test]
    fn every_rule_stops_once_all_clauses_are_satisfied() {
        let cnf = Cnf {
            variables: 2,
            clauses: vec![vec![1, 2], vec![-1, 2]],
            tautologies: 0,
        };
        let formula = Arc::new(Formula::new(&cnf));
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut s = Solution::random(formula, &mut rng);
        while s.unsat_count() > 0 {
            let var = Gsat.pick(&s, &mut rng).unwrap();
            s.flip(var);
        }
        for mut rule in rules() {
            assert_eq!(rule.pick(&s, &mut rng), None, "{}", rule.name());
        }
    }
}
