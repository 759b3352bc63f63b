//! The report of the protocol of Sect. 5: the numbers of `reproduce.json`
//! ([`ReproduceSummary::from_runs`]) and the text of REPORT.md ([`render_report`]), each beside
//! the paper's own figures ([`paper`]).

mod markdown;
pub mod paper;
mod summary;

pub use markdown::{
    ALPHA, Figures, IMPROVEMENT_TOLERANCE_POINTS, MapFigure, SHARE_TOLERANCE, render_report,
};
pub use summary::{
    ArmChoices, ArmExploitation, BaselineRow, BaselineSummary, ExploitationRuns, LearningRuns,
    LearningSummary, MannWhitneyRow, ReproduceRuns, ReproduceSummary, RunChoices, RunOutcome,
    SelectorRuns, SingleBehaviourRuns,
};

#[cfg(test)]
mod tests;
