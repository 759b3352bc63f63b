use super::{Acceptance, Tally};

/// The robotic move acceptance: every heuristic is taken, because undoing a move would mean
/// driving back to where the robot was (Sect. 3.2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AlwaysAccept;

impl Acceptance for AlwaysAccept {
    fn accepts(&self, _tally: &Tally) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn always_accept_takes_even_a_unanimous_reject() {
        assert!(AlwaysAccept.accepts(&Tally {
            accepts: 0,
            answers: 9
        }));
    }
}
