//! Properties of the group acceptance rule `Σ d_n / N ≥ δ` (Sect. 3.2).

use hh_core::{Acceptance, GroupThreshold, Tally};
use proptest::prelude::*;

fn tally() -> impl Strategy<Value = Tally> {
    (0u32..=1000)
        .prop_flat_map(|answers| (0..=answers).prop_map(move |accepts| Tally { accepts, answers }))
}

proptest! {
    #[test]
    fn a_larger_delta_never_accepts_what_a_smaller_delta_rejects(
        tally in tally(),
        a in 0.0..=1.0f64,
        b in 0.0..=1.0f64,
    ) {
        let (small, large) = (a.min(b), a.max(b));
        let small = GroupThreshold::new(small).unwrap();
        let large = GroupThreshold::new(large).unwrap();
        prop_assert!(!large.accepts(&tally) || small.accepts(&tally));
    }

    #[test]
    fn acceptance_is_the_share_of_accepts_against_delta(tally in tally(), delta in 0.0..=1.0f64) {
        let rule = GroupThreshold::new(delta).unwrap();
        let share = f64::from(tally.accepts) / f64::from(tally.answers.max(1));
        // Away from the boundary the share decides; with no answers nothing is accepted.
        if tally.answers == 0 {
            prop_assert!(!rule.accepts(&tally));
        } else if (share - delta).abs() > 1e-12 {
            prop_assert_eq!(rule.accepts(&tally), share >= delta);
        }
    }

    #[test]
    fn a_unanimous_group_accepts_at_any_delta(answers in 1u32..1000, delta in 0.0..=1.0f64) {
        let rule = GroupThreshold::new(delta).unwrap();
        let unanimous = Tally { accepts: answers, answers };
        prop_assert!(rule.accepts(&unanimous));
    }
}
