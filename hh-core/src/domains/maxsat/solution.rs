//! A truth assignment with incremental bookkeeping, so a flip costs the occurrences of one
//! variable: per clause the number of true literals, per variable its make and break counts
//! (clauses a flip would satisfy / falsify), and the set of unsatisfied clauses.

use std::sync::Arc;

use rand::{Rng, RngExt};

use super::cnf::Cnf;

/// One literal: a 0-based variable and its sign.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Literal {
    /// The variable, 0-based.
    pub var: u32,
    /// Whether the literal is the variable itself (`true`) or its negation.
    pub positive: bool,
}

/// The fixed part: clauses as literal slices, and where each variable occurs.
#[derive(Debug)]
pub struct Formula {
    literals: Vec<Literal>,
    /// Clause c is `literals[starts[c]..starts[c + 1]]`.
    starts: Vec<usize>,
    /// Per variable: `(clause, sign)` of each occurrence.
    occurrences: Vec<Vec<(u32, bool)>>,
}

impl Formula {
    /// The formula of `cnf`, indexed for incremental flips.
    pub fn new(cnf: &Cnf) -> Self {
        let mut literals = Vec::new();
        let mut starts = vec![0];
        let mut occurrences = vec![Vec::new(); cnf.variables];
        for (c, clause) in cnf.clauses.iter().enumerate() {
            for &l in clause {
                let var = l.unsigned_abs() - 1;
                literals.push(Literal {
                    var,
                    positive: l > 0,
                });
                occurrences[var as usize].push((c as u32, l > 0));
            }
            starts.push(literals.len());
        }
        Self {
            literals,
            starts,
            occurrences,
        }
    }

    /// The number of variables.
    pub fn variables(&self) -> usize {
        self.occurrences.len()
    }

    /// The number of clauses (tautologies left out).
    pub fn clauses(&self) -> usize {
        self.starts.len() - 1
    }

    /// The literals of clause `c`.
    pub fn clause(&self, c: usize) -> &[Literal] {
        &self.literals[self.starts[c]..self.starts[c + 1]]
    }
}

/// The changing part, over a formula it shares (an `Arc`, so a solution owns what it needs and
/// can be a benchmark's context).
#[derive(Clone, Debug)]
pub struct Solution {
    formula: Arc<Formula>,
    value: Vec<bool>,
    true_literals: Vec<u32>,
    make: Vec<u32>,
    brk: Vec<u32>,
    /// The unsatisfied clauses, and each clause's position in that list (or `u32::MAX`).
    unsat: Vec<u32>,
    unsat_pos: Vec<u32>,
    /// Flip number at which each variable was last flipped (0: never).
    last_flip: Vec<u64>,
    flips: u64,
    best_unsat: usize,
}

impl Solution {
    /// A uniformly random assignment.
    pub fn random(formula: Arc<Formula>, rng: &mut dyn Rng) -> Self {
        let n = formula.variables();
        let m = formula.clauses();
        let mut s = Self {
            formula,
            value: (0..n).map(|_| rng.random_bool(0.5)).collect(),
            true_literals: vec![0; m],
            make: vec![0; n],
            brk: vec![0; n],
            unsat: Vec::new(),
            unsat_pos: vec![u32::MAX; m],
            last_flip: vec![0; n],
            flips: 0,
            best_unsat: 0,
        };
        s.recount();
        s.best_unsat = s.unsat.len();
        s
    }

    /// The formula.
    pub fn formula(&self) -> &Formula {
        &self.formula
    }

    /// How many clauses are unsatisfied now.
    pub fn unsat_count(&self) -> usize {
        self.unsat.len()
    }

    /// The fewest unsatisfied clauses seen since the start.
    pub fn best_unsat(&self) -> usize {
        self.best_unsat
    }

    /// Clauses newly satisfied minus clauses newly falsified if `var` were flipped.
    pub fn gain(&self, var: usize) -> i64 {
        i64::from(self.make[var]) - i64::from(self.brk[var])
    }

    /// Clauses that `var` alone satisfies (a flip would falsify them).
    pub fn break_count(&self, var: usize) -> u32 {
        self.brk[var]
    }

    /// The flip number at which `var` was last flipped (0: never).
    pub fn last_flip(&self, var: usize) -> u64 {
        self.last_flip[var]
    }

    /// Whether clause `c` is unsatisfied.
    #[cfg(test)]
    pub fn is_unsat(&self, c: usize) -> bool {
        self.true_literals[c] == 0
    }

    /// A uniformly random unsatisfied clause, if there is one.
    pub fn random_unsat_clause(&self, rng: &mut dyn Rng) -> Option<&[Literal]> {
        if self.unsat.is_empty() {
            return None;
        }
        let c = self.unsat[rng.random_range(0..self.unsat.len())];
        Some(self.formula.clause(c as usize))
    }

    /// Recomputes all bookkeeping from the assignment alone.
    fn recount(&mut self) {
        self.make.fill(0);
        self.brk.fill(0);
        self.unsat.clear();
        self.unsat_pos.fill(u32::MAX);
        let formula = Arc::clone(&self.formula);
        for c in 0..formula.clauses() {
            let clause = formula.clause(c);
            let t = clause.iter().filter(|&&l| self.is_true(l)).count();
            self.true_literals[c] = t as u32;
            match t {
                0 => {
                    self.add_unsat(c);
                    clause.iter().for_each(|l| self.make[l.var as usize] += 1);
                }
                1 => {
                    let sole = self.sole_true_var(c);
                    self.brk[sole] += 1;
                }
                _ => {}
            }
        }
    }

    fn is_true(&self, l: Literal) -> bool {
        self.value[l.var as usize] == l.positive
    }

    /// The variable of the only true literal of clause `c`.
    fn sole_true_var(&self, c: usize) -> usize {
        let clause = self.formula.clause(c);
        clause
            .iter()
            .find(|&&l| self.is_true(l))
            .map_or(0, |l| l.var as usize)
    }

    fn add_unsat(&mut self, c: usize) {
        self.unsat_pos[c] = self.unsat.len() as u32;
        self.unsat.push(c as u32);
    }

    fn remove_unsat(&mut self, c: usize) {
        let pos = self.unsat_pos[c] as usize;
        let last = *self.unsat.last().expect("c is unsatisfied");
        self.unsat.swap_remove(pos);
        if last as usize != c {
            self.unsat_pos[last as usize] = pos as u32;
        }
        self.unsat_pos[c] = u32::MAX;
    }

    /// Flips `var`, updating the bookkeeping of the clauses it occurs in.
    pub fn flip(&mut self, var: usize) {
        self.value[var] = !self.value[var];
        self.flips += 1;
        self.last_flip[var] = self.flips;
        let formula = Arc::clone(&self.formula);
        for &(c, positive) in &formula.occurrences[var] {
            let c = c as usize;
            let before = self.true_literals[c];
            if positive == self.value[var] {
                self.true_literals[c] += 1;
                match before {
                    0 => {
                        self.remove_unsat(c);
                        formula
                            .clause(c)
                            .iter()
                            .for_each(|l| self.make[l.var as usize] -= 1);
                        self.brk[var] += 1;
                    }
                    1 => {
                        // The other true literal is no longer alone.
                        let other = formula
                            .clause(c)
                            .iter()
                            .find(|l| l.var as usize != var && self.is_true(**l));
                        self.brk[other.expect("one true literal").var as usize] -= 1;
                    }
                    _ => {}
                }
            } else {
                self.true_literals[c] -= 1;
                match before {
                    1 => {
                        self.add_unsat(c);
                        formula
                            .clause(c)
                            .iter()
                            .for_each(|l| self.make[l.var as usize] += 1);
                        self.brk[var] -= 1;
                    }
                    2 => {
                        let sole = self.sole_true_var(c);
                        self.brk[sole] += 1;
                    }
                    _ => {}
                }
            }
        }
        self.best_unsat = self.best_unsat.min(self.unsat.len());
    }

    /// Recounts from scratch and compares with the incremental bookkeeping (for tests).
    #[cfg(test)]
    pub fn assert_consistent(&self) {
        let mut fresh = self.clone();
        fresh.recount();
        assert_eq!(self.true_literals, fresh.true_literals);
        assert_eq!(self.make, fresh.make);
        assert_eq!(self.brk, fresh.brk);
        let (mut listed, mut expected) = (self.unsat.clone(), fresh.unsat);
        listed.sort_unstable();
        expected.sort_unstable();
        assert_eq!(listed, expected);
        for (pos, &c) in self.unsat.iter().enumerate() {
            assert_eq!(self.unsat_pos[c as usize] as usize, pos);
        }
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::super::cnf::random_ksat;
    use super::*;

    #[test]
    fn incremental_bookkeeping_matches_a_recount_after_every_flip() {
        let cnf = random_ksat(30, 130, 3, 9);
        let formula = Arc::new(Formula::new(&cnf));
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut s = Solution::random(Arc::clone(&formula), &mut rng);
        s.assert_consistent();
        for _ in 0..500 {
            let var = rng.random_range(0..formula.variables());
            let (unsat, gain) = (s.unsat_count() as i64, s.gain(var));
            s.flip(var);
            assert_eq!(s.unsat_count() as i64, unsat - gain);
            s.assert_consistent();
        }
        assert!(s.best_unsat() <= s.unsat_count());
    }
}
