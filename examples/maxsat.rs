//! MAX-SAT with hh-core: a classic HyFlex-style domain, to show the engine is domain-free.
//!
//! The solution is a truth assignment; the heuristic repository holds four flip heuristics
//! (random walk, GSAT, WalkSAT, Novelty); one iteration of the hyper-heuristic lets the chosen
//! heuristic make a few flips, and the objective is the number of clauses gained over that
//! iteration (higher is better). Two learning configurations — `AgentConfig::default()` and the
//! paper's Table 1 (`AgentConfig::paper()`) — are compared with simple random selection over
//! many seeds.
//!
//! ```text
//! cargo run --release --example maxsat -- [FILE.cnf] [--seeds N] [--iterations N] [--flips N]
//! ```
//!
//! Without a file, a random 3-SAT instance (200 variables, 852 clauses) is generated from a
//! fixed seed. A malformed file is reported with its line number (exit code 2).

use std::process::ExitCode;
use std::time::Instant;

use hh_core::{AgentConfig, AnySelector, Engine, Heuristic, MaxIterations};

use cnf::Cnf;
use heuristics::{Flips, Gsat, Novelty, RandomWalk, WalkSat};
use solution::Solution;

/// DIMACS CNF: parsing with line-numbered errors, and random k-SAT generation.
mod cnf {
    use std::fmt;

    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A formula over variables `1..=variables`; a clause is a list of non-zero DIMACS literals
    /// (`v` or `-v`) without repeats. Tautological clauses (`x ∨ ¬x ∨ …`) are always satisfied,
    /// so they are counted but not kept.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Cnf {
        pub variables: usize,
        pub clauses: Vec<Vec<i32>>,
        pub tautologies: usize,
    }

    /// What is wrong with a CNF file, and on which line (1-based).
    #[derive(Clone, Debug, PartialEq, Eq)]
    pub struct ParseError {
        pub line: usize,
        pub message: String,
    }

    impl fmt::Display for ParseError {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "line {}: {}", self.line, self.message)
        }
    }

    impl std::error::Error for ParseError {}

    /// The header `p cnf V C`: the declared numbers of variables and clauses.
    struct Header {
        variables: usize,
        declared: usize,
    }

    /// Parses DIMACS CNF: `c` comment lines, one `p cnf V C` header, then clauses of
    /// integer literals each ended by `0` (a clause may span lines, a line may hold several).
    /// A line starting with `%` ends the data (the SATLIB convention).
    pub fn parse(text: &str) -> Result<Cnf, ParseError> {
        let mut header: Option<Header> = None;
        let mut cnf = Cnf {
            variables: 0,
            clauses: Vec::new(),
            tautologies: 0,
        };
        let mut pending: Vec<i32> = Vec::new();
        let mut last_line = 0;
        for (index, raw) in text.lines().enumerate() {
            let line = index + 1;
            last_line = line;
            let error = |message: String| ParseError { line, message };
            let content = raw.trim();
            if content.is_empty() || content.starts_with('c') {
                continue;
            }
            if content.starts_with('%') {
                break;
            }
            if content.starts_with('p') {
                if header.is_some() {
                    return Err(error("a second `p cnf` header".into()));
                }
                let h = parse_header(content).map_err(error)?;
                cnf.variables = h.variables;
                header = Some(h);
                continue;
            }
            let Some(h) = &header else {
                return Err(error(format!(
                    "`{content}` comes before the `p cnf <variables> <clauses>` header"
                )));
            };
            for token in content.split_whitespace() {
                let literal: i32 = token
                    .parse()
                    .map_err(|_| error(format!("`{token}` is not an integer literal")))?;
                if literal != 0 {
                    if literal.unsigned_abs() as usize > h.variables {
                        return Err(error(format!(
                            "literal {literal} names variable {} but the header declares {} \
                             variables",
                            literal.unsigned_abs(),
                            h.variables
                        )));
                    }
                    pending.push(literal);
                    continue;
                }
                if pending.is_empty() {
                    return Err(error(
                        "empty clause (a `0` with no literals before it)".into(),
                    ));
                }
                if cnf.clauses.len() + cnf.tautologies == h.declared {
                    return Err(error(format!(
                        "more clauses than the {} the header declares",
                        h.declared
                    )));
                }
                add_clause(&mut cnf, &mut pending);
            }
        }
        let line = last_line.max(1);
        let Some(h) = header else {
            return Err(ParseError {
                line,
                message: "no `p cnf <variables> <clauses>` header".into(),
            });
        };
        if !pending.is_empty() {
            return Err(ParseError {
                line,
                message: "the last clause does not end with 0".into(),
            });
        }
        let found = cnf.clauses.len() + cnf.tautologies;
        if found != h.declared {
            return Err(ParseError {
                line,
                message: format!(
                    "the file holds {found} clauses but the header declares {}",
                    h.declared
                ),
            });
        }
        Ok(cnf)
    }

    fn parse_header(content: &str) -> Result<Header, String> {
        let tokens: Vec<&str> = content.split_whitespace().collect();
        let count = |token: &str, what: &str| {
            token
                .parse::<usize>()
                .map_err(|_| format!("the header's {what} `{token}` is not a non-negative integer"))
        };
        match tokens.as_slice() {
            ["p", "cnf", v, c] => {
                let variables = count(v, "variable count")?;
                if variables > i32::MAX as usize {
                    return Err(format!("{variables} variables are too many"));
                }
                Ok(Header {
                    variables,
                    declared: count(c, "clause count")?,
                })
            }
            _ => Err(format!(
                "malformed header `{content}`: expected `p cnf <variables> <clauses>`"
            )),
        }
    }

    /// Moves `pending` into the formula: repeats removed, tautologies counted.
    fn add_clause(cnf: &mut Cnf, pending: &mut Vec<i32>) {
        pending.sort_unstable_by_key(|l| (l.unsigned_abs(), *l));
        pending.dedup();
        if pending.windows(2).any(|w| w[0] == -w[1]) {
            cnf.tautologies += 1;
            pending.clear();
        } else {
            cnf.clauses.push(std::mem::take(pending));
        }
    }

    /// Uniform random k-SAT: each clause has `k` distinct variables with random signs.
    pub fn random_ksat(variables: usize, clauses: usize, k: usize, seed: u64) -> Cnf {
        assert!(k <= variables && variables <= i32::MAX as usize);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let clauses = (0..clauses)
            .map(|_| {
                let mut clause: Vec<i32> = Vec::with_capacity(k);
                while clause.len() < k {
                    let v = rng.random_range(1..=variables) as i32;
                    if !clause.iter().any(|l| l.abs() == v) {
                        clause.push(if rng.random_bool(0.5) { v } else { -v });
                    }
                }
                clause
            })
            .collect();
        Cnf {
            variables,
            clauses,
            tautologies: 0,
        }
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        fn error_of(text: &str) -> ParseError {
            parse(text).expect_err("the file is malformed")
        }

        #[test]
        fn comments_headers_and_clauses_spanning_lines_are_read() {
            let text = "c a comment\nc\np cnf 3 4\n1 -2\n 3 0 -1 0\n\n2 3 -3 0\n2 2 -1 0\n";
            let cnf = parse(text).unwrap();
            assert_eq!(cnf.variables, 3);
            assert_eq!(cnf.clauses, vec![vec![1, -2, 3], vec![-1], vec![-1, 2]]);
            assert_eq!(cnf.tautologies, 1);
        }

        #[test]
        fn satlib_percent_terminator_ends_the_data() {
            let cnf = parse("p cnf 2 1\n1 2 0\n%\n0\n\n").unwrap();
            assert_eq!(cnf.clauses, vec![vec![1, 2]]);
        }

        #[test]
        fn the_sample_file_parses() {
            let cnf = parse(include_str!("data/small.cnf")).unwrap();
            assert_eq!((cnf.variables, cnf.clauses.len()), (20, 91));
        }

        #[test]
        fn a_bad_token_is_reported_with_its_line() {
            let err = error_of("c x\np cnf 3 2\n1 2 0\n3 x 0\n");
            assert_eq!(err.line, 4);
            assert!(err.to_string().contains("`x` is not an integer"), "{err}");
        }

        #[test]
        fn a_literal_beyond_the_declared_variables_is_an_error() {
            let err = error_of("p cnf 3 1\n1 -4 0\n");
            assert_eq!(err.line, 2);
            assert!(err.message.contains("variable 4"), "{err}");
        }

        #[test]
        fn clauses_before_the_header_or_a_second_header_are_errors() {
            assert_eq!(error_of("1 2 0\np cnf 2 1\n").line, 1);
            assert_eq!(error_of("p cnf 2 1\np cnf 2 1\n1 0\n").line, 2);
            assert_eq!(
                error_of("c only\n\n").message,
                "no `p cnf <variables> <clauses>` header"
            );
        }

        #[test]
        fn a_malformed_header_is_an_error() {
            for header in ["p cnf 3", "p dnf 3 1", "p cnf -3 1", "p cnf 3 one"] {
                let err = error_of(&format!("c\n{header}\n1 0\n"));
                assert_eq!(err.line, 2, "{header}: {err}");
            }
        }

        #[test]
        fn clause_counts_must_match_the_header() {
            let err = error_of("p cnf 2 1\n1 0\n2 0\n");
            assert_eq!(err.line, 3);
            assert!(err.message.contains("more clauses"), "{err}");
            let err = error_of("p cnf 2 3\n1 0\n2 0\n");
            assert!(err.message.contains("holds 2 clauses"), "{err}");
        }

        #[test]
        fn an_unterminated_or_empty_clause_is_an_error() {
            let err = error_of("p cnf 2 1\n1 2\n");
            assert_eq!(err.line, 2);
            assert!(err.message.contains("does not end with 0"), "{err}");
            assert_eq!(error_of("p cnf 2 1\n0\n").line, 2);
        }

        #[test]
        fn random_ksat_has_distinct_variables_per_clause() {
            let cnf = random_ksat(20, 85, 3, 4);
            assert_eq!(cnf.clauses.len(), 85);
            for c in &cnf.clauses {
                assert!(c[0].abs() != c[1].abs() && c[1].abs() != c[2].abs());
                assert!(c.iter().all(|l| (1..=20).contains(&l.abs())));
            }
            assert_eq!(cnf, random_ksat(20, 85, 3, 4));
        }
    }
}

/// A truth assignment with incremental bookkeeping, so a flip costs the occurrences of one
/// variable: per clause the number of true literals, per variable its make and break counts
/// (clauses a flip would satisfy / falsify), and the set of unsatisfied clauses.
mod solution {
    use rand::{Rng, RngExt};

    use crate::cnf::Cnf;

    /// One literal: a 0-based variable and its sign.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub struct Literal {
        pub var: u32,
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

        pub fn variables(&self) -> usize {
            self.occurrences.len()
        }

        pub fn clauses(&self) -> usize {
            self.starts.len() - 1
        }

        pub fn clause(&self, c: usize) -> &[Literal] {
            &self.literals[self.starts[c]..self.starts[c + 1]]
        }
    }

    /// The changing part, over a formula.
    #[derive(Clone, Debug)]
    pub struct Solution<'f> {
        formula: &'f Formula,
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

    impl<'f> Solution<'f> {
        /// A uniformly random assignment.
        pub fn random(formula: &'f Formula, rng: &mut dyn Rng) -> Self {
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

        pub fn formula(&self) -> &'f Formula {
            self.formula
        }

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
        pub fn random_unsat_clause(&self, rng: &mut dyn Rng) -> Option<&'f [Literal]> {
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
            let formula = self.formula;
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
            let formula = self.formula;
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

        use super::*;
        use crate::cnf::random_ksat;

        #[test]
        fn incremental_bookkeeping_matches_a_recount_after_every_flip() {
            let cnf = random_ksat(30, 130, 3, 9);
            let formula = Formula::new(&cnf);
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            let mut s = Solution::random(&formula, &mut rng);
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
}

/// The heuristic repository: flip rules, each run a few times per iteration.
mod heuristics {
    use hh_core::Heuristic;
    use rand::{Rng, RngExt};

    use crate::solution::{Literal, Solution};

    /// Chooses the next variable to flip, or `None` when every clause is satisfied.
    pub trait FlipRule {
        fn name(&self) -> &str;
        fn pick(&mut self, s: &Solution<'_>, rng: &mut dyn Rng) -> Option<usize>;
    }

    /// A flip rule as a low-level heuristic: one `apply` makes `per_iteration` flips.
    pub struct Flips<R> {
        pub rule: R,
        pub per_iteration: usize,
    }

    impl<'f, R: FlipRule> Heuristic<Solution<'f>> for Flips<R> {
        fn name(&self) -> &str {
            self.rule.name()
        }

        fn apply(&mut self, s: &mut Solution<'f>, rng: &mut dyn Rng) {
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

        fn pick(&mut self, s: &Solution<'_>, rng: &mut dyn Rng) -> Option<usize> {
            (s.unsat_count() > 0).then(|| rng.random_range(0..s.formula().variables()))
        }
    }

    /// GSAT: flip the variable with the best gain (make − break) over the whole formula.
    pub struct Gsat;

    impl FlipRule for Gsat {
        fn name(&self) -> &str {
            "gsat"
        }

        fn pick(&mut self, s: &Solution<'_>, rng: &mut dyn Rng) -> Option<usize> {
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
        pub noise: f64,
    }

    impl FlipRule for WalkSat {
        fn name(&self) -> &str {
            "walksat"
        }

        fn pick(&mut self, s: &Solution<'_>, rng: &mut dyn Rng) -> Option<usize> {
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
        pub noise: f64,
    }

    impl FlipRule for Novelty {
        fn name(&self) -> &str {
            "novelty"
        }

        fn pick(&mut self, s: &Solution<'_>, rng: &mut dyn Rng) -> Option<usize> {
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

        use super::*;
        use crate::cnf::{Cnf, random_ksat};
        use crate::solution::Formula;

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
            let formula = Formula::new(&random_ksat(40, 180, 3, 1));
            let mut rng = ChaCha8Rng::seed_from_u64(5);
            let mut s = Solution::random(&formula, &mut rng);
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
            let formula = Formula::new(&cnf);
            let mut rng = ChaCha8Rng::seed_from_u64(0);
            let mut s = Solution::random(&formula, &mut rng);
            while s.unsat_count() > 0 {
                let var = Gsat.pick(&s, &mut rng).unwrap();
                s.flip(var);
            }
            for mut rule in rules() {
                assert_eq!(rule.pick(&s, &mut rng), None, "{}", rule.name());
            }
        }
    }
}

/// The command line.
#[derive(Clone, Debug, PartialEq)]
struct Options {
    file: Option<String>,
    seeds: u64,
    iterations: u64,
    flips: usize,
}

const USAGE: &str = "\
MAX-SAT with hh-core: learning (AgentConfig::default() and Table 1) against simple random
selection of four flip heuristics (random walk, GSAT, WalkSAT, Novelty).

usage: cargo run --release --example maxsat -- [FILE.cnf] [options]

  FILE.cnf          a DIMACS CNF file; without it, random 3-SAT (200 variables, 852 clauses)
  --seeds N         runs per strategy, seeds 0..N (default 30)
  --iterations N    hyper-heuristic iterations per run (default 200)
  --flips N         flips per iteration (default 10)
  --help            this text";

/// `Ok(None)` asks for the help text.
fn parse_options(args: impl IntoIterator<Item = String>) -> Result<Option<Options>, String> {
    let mut options = Options {
        file: None,
        seeds: 30,
        iterations: 200,
        flips: 10,
    };
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        let mut number = |name: &str| -> Result<u64, String> {
            let value = args.next().ok_or(format!("{name} needs a value"))?;
            match value.parse::<u64>() {
                Ok(n) if n > 0 => Ok(n),
                _ => Err(format!("{name} `{value}` is not a positive integer")),
            }
        };
        match arg.as_str() {
            "--help" | "-h" => return Ok(None),
            "--seeds" => options.seeds = number("--seeds")?,
            "--iterations" => options.iterations = number("--iterations")?,
            "--flips" => options.flips = number("--flips")? as usize,
            flag if flag.starts_with('-') => return Err(format!("unknown option `{flag}`")),
            file if options.file.is_none() => options.file = Some(file.to_string()),
            extra => return Err(format!("unexpected argument `{extra}`: only one file")),
        }
    }
    Ok(Some(options))
}

/// The seed of the generated instance (printed, so a run can be reproduced).
const INSTANCE_SEED: u64 = 2026;

fn load(options: &Options) -> Result<(String, Cnf), String> {
    match &options.file {
        None => Ok((
            format!("random 3-SAT (seed {INSTANCE_SEED})"),
            cnf::random_ksat(200, 852, 3, INSTANCE_SEED),
        )),
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
            let cnf = cnf::parse(&text).map_err(|e| format!("{path}: {e}"))?;
            Ok((path.clone(), cnf))
        }
    }
}

/// The four flip heuristics, each making `per_iteration` flips per iteration.
fn repository<'f>(per_iteration: usize) -> Vec<Box<dyn Heuristic<Solution<'f>>>> {
    vec![
        Box::new(Flips {
            rule: RandomWalk,
            per_iteration,
        }),
        Box::new(Flips {
            rule: Gsat,
            per_iteration,
        }),
        Box::new(Flips {
            rule: WalkSat { noise: 0.5 },
            per_iteration,
        }),
        Box::new(Flips {
            rule: Novelty { noise: 0.5 },
            per_iteration,
        }),
    ]
}

/// The outcome of one run.
struct RunResult {
    best_unsat: usize,
    counts: Vec<u64>,
}

/// One run of the hyper-heuristic with `config` from the seed's random assignment.
fn run(
    formula: &solution::Formula,
    config: &AgentConfig,
    seed: u64,
    options: &Options,
) -> RunResult {
    use rand::SeedableRng;

    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut s = Solution::random(formula, &mut rng);
    // f_t: clauses gained over the iteration (higher is better).
    let mut previous = s.unsat_count();
    let objective = move |s: &Solution<'_>| {
        let gained = previous as f64 - s.unsat_count() as f64;
        previous = s.unsat_count();
        gained
    };
    let mut engine = Engine::new(repository(options.flips), objective, config, seed)
        .expect("the configuration is valid")
        .terminate_when(MaxIterations(options.iterations));
    let report = engine.run(&mut s).expect("a termination criterion is set");
    RunResult {
        best_unsat: s.best_unsat(),
        counts: report.counts,
    }
}

/// Mean, best and worst of the runs' best unsatisfied counts, and the mean share of each
/// heuristic.
fn summarise(name: &str, results: &[RunResult], heuristic_names: &[String]) {
    let unsat: Vec<usize> = results.iter().map(|r| r.best_unsat).collect();
    let mean = unsat.iter().sum::<usize>() as f64 / unsat.len() as f64;
    let best = unsat.iter().min().copied().unwrap_or(0);
    let worst = unsat.iter().max().copied().unwrap_or(0);
    let solved = unsat.iter().filter(|&&u| u == 0).count();
    println!("{name:<38} {mean:>10.2} {best:>6} {worst:>6} {solved:>7}");
    let total: u64 = results.iter().flat_map(|r| &r.counts).sum();
    let shares: Vec<String> = heuristic_names
        .iter()
        .enumerate()
        .map(|(i, h)| {
            let used: u64 = results.iter().map(|r| r.counts[i]).sum();
            format!("{h} {:.0}%", 100.0 * used as f64 / total.max(1) as f64)
        })
        .collect();
    println!("{:<38} heuristic use: {}", "", shares.join(", "));
}

fn main() -> ExitCode {
    let options = match parse_options(std::env::args().skip(1)) {
        Ok(Some(options)) => options,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(message) => {
            eprintln!("error: {message}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    let (source, cnf) = match load(&options) {
        Ok(loaded) => loaded,
        Err(message) => {
            eprintln!("error: {message}");
            return ExitCode::from(2);
        }
    };
    let formula = solution::Formula::new(&cnf);
    println!(
        "MAX-SAT: {source}, {} variables, {} clauses{}",
        cnf.variables,
        cnf.clauses.len() + cnf.tautologies,
        match cnf.tautologies {
            0 => String::new(),
            n => format!(" ({n} tautological, always satisfied)"),
        }
    );
    println!(
        "{} seeds x {} iterations x {} flips; objective f_t = clauses gained over the iteration\n",
        options.seeds, options.iterations, options.flips
    );
    let strategies = [
        ("AgentConfig::default()", AgentConfig::default()),
        ("AgentConfig::paper() (Table 1)", AgentConfig::paper()),
        (
            "simple random",
            AgentConfig::paper().with_selector(AnySelector::Random),
        ),
    ];
    let names: Vec<String> = repository(1).iter().map(|h| h.name().to_string()).collect();
    println!(
        "{:<38} {:>10} {:>6} {:>6} {:>7}",
        "best unsatisfied clauses per run", "mean", "best", "worst", "solved"
    );
    let started = Instant::now();
    let results: Vec<Vec<RunResult>> = strategies
        .iter()
        .map(|(name, config)| {
            let results: Vec<RunResult> = (0..options.seeds)
                .map(|seed| run(&formula, config, seed, &options))
                .collect();
            summarise(name, &results, &names);
            results
        })
        .collect();
    // Every strategy starts each seed from the same assignment: compare the default with simple
    // random seed by seed.
    let (mut better, mut equal, mut worse) = (0, 0, 0);
    for (l, r) in results[0].iter().zip(&results[2]) {
        match l.best_unsat.cmp(&r.best_unsat) {
            std::cmp::Ordering::Less => better += 1,
            std::cmp::Ordering::Equal => equal += 1,
            std::cmp::Ordering::Greater => worse += 1,
        }
    }
    println!(
        "\nseed by seed, the default is better than simple random on {better}, equal on {equal}, \
         worse on {worse} ({:.1} s)",
        started.elapsed().as_secs_f64()
    );
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(list: &[&str]) -> Result<Option<Options>, String> {
        parse_options(list.iter().map(|s| s.to_string()))
    }

    #[test]
    fn options_have_defaults_and_accept_a_file() {
        let o = args(&["f.cnf", "--seeds", "3"]).unwrap().unwrap();
        assert_eq!(o.file.as_deref(), Some("f.cnf"));
        assert_eq!((o.seeds, o.iterations, o.flips), (3, 200, 10));
        assert_eq!(args(&["--help"]), Ok(None));
    }

    #[test]
    fn bad_options_are_errors_naming_them() {
        assert!(args(&["--seeds"]).unwrap_err().contains("--seeds"));
        assert!(
            args(&["--iterations", "0"])
                .unwrap_err()
                .contains("positive")
        );
        assert!(args(&["--fast"]).unwrap_err().contains("--fast"));
        assert!(args(&["a.cnf", "b.cnf"]).unwrap_err().contains("b.cnf"));
    }
}
