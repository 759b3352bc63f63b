//! DIMACS CNF: parsing with line-numbered errors, and random k-SAT generation.

use std::fmt;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A formula over variables `1..=variables`; a clause is a list of non-zero DIMACS literals
/// (`v` or `-v`) without repeats. Tautological clauses (`x ∨ ¬x ∨ …`) are always satisfied,
/// so they are counted but not kept.
#[derive(Clone, Debug, PartialEq)]
pub struct Cnf {
    /// The number of variables the header declares.
    pub variables: usize,
    /// The clauses kept (tautologies left out).
    pub clauses: Vec<Vec<i32>>,
    /// How many tautological clauses the file held.
    pub tautologies: usize,
}

/// What is wrong with a CNF file, and on which line (1-based).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// The line, 1-based.
    pub line: usize,
    /// What is wrong there.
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
        let cnf = parse(include_str!("../../../examples/maxsat/small.cnf")).unwrap();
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
