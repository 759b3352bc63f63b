//! What a cleaning run adds to its trace: the header's label and the dirt map after every
//! iteration (and at the start).

use hh_swarm::run::trace::{RunLabel, TraceGrid, TraceMetric};

use super::Scenario;
use crate::dirt::{CellKind, DirtGrid};

/// The header's label of a run of `scenario`.
pub(super) fn label(scenario: &Scenario) -> RunLabel {
    RunLabel {
        domain: "cleaning".into(),
        layout: scenario.layout_name(),
        seed: scenario.seed,
        metric: TraceMetric {
            name: "area cleaned".into(),
            unit: "unit areas".into(),
        },
    }
}

/// The dirt map after `iteration` (0: the start): gap and obstacle cells hold no value.
pub(super) fn dirt(grid: &DirtGrid, iteration: u32, tick: u64) -> TraceGrid {
    let (nx, ny) = grid.cells();
    let origin = grid.origin();
    let values = (0..ny).flat_map(|j| {
        (0..nx).map(move |i| match grid.cell(i, j) {
            (CellKind::Surface(_), dirt) => Some(dirt),
            _ => None,
        })
    });
    TraceGrid::encode(
        "dirt",
        iteration,
        tick,
        (origin.x, origin.y),
        grid.cell_m(),
        (nx, ny),
        values,
    )
}
