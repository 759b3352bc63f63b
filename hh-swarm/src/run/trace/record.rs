//! The trace's records, one per line, told apart by their `kind`.

use base64::Engine;
use base64::engine::general_purpose::STANDARD;
use serde::{Deserialize, Serialize};

use crate::sim::facade::{Facade, Obstacle, Rect};

/// One line of a trace.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum TraceLine {
    Header(TraceHeader),
    Frame(TraceFrame),
    Grid(TraceGrid),
    Fall(TraceFall),
    Iteration(TraceIteration),
    End(TraceEnd),
}

/// The first line: what was run, on which facade, with which clock.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceHeader {
    /// Always [`super::FORMAT`].
    pub format: String,
    /// [`super::VERSION`] when written by this build.
    pub version: u32,
    /// The task: `cleaning` or `rendezvous`.
    pub domain: String,
    /// The layout's name (`flat`, `gaps`, …, or `custom`).
    pub layout: String,
    pub seed: u64,
    /// Robots at the start.
    pub robots: usize,
    /// Robot body radius, metres.
    pub robot_radius_m: f64,
    /// Simulation tick, seconds.
    pub tick_s: f64,
    /// Ticks in one decision interval.
    pub iteration_ticks: u64,
    /// Decision intervals the run was configured for (it may stop earlier).
    pub iterations: u32,
    /// Ticks between two frames.
    pub frame_every_ticks: u64,
    /// The behaviour repository, in order; robots' tags are these names (or empty).
    pub behaviours: Vec<String>,
    /// What each iteration record's `metric` measures.
    pub metric: TraceMetric,
    pub facade: TraceFacade,
}

/// The per-iteration figure of merit of the run's task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceMetric {
    /// For people (`area cleaned`, `swarm diameter`).
    pub name: String,
    /// Its unit (`unit areas`, `m`).
    pub unit: String,
}

/// The facade as drawn: its rectangle, surfaces, obstacles and barrier rectangles (metres; a
/// point of the rectangle on no surface is a gap or drop).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceFacade {
    pub width_m: f64,
    pub height_m: f64,
    pub surfaces: Vec<Rect>,
    pub obstacles: Vec<Obstacle>,
    pub barriers: Vec<Rect>,
}

impl From<&Facade> for TraceFacade {
    fn from(facade: &Facade) -> Self {
        let bounds = facade.bounds();
        Self {
            width_m: bounds.width_m(),
            height_m: bounds.height_m(),
            surfaces: facade.surfaces().to_vec(),
            obstacles: facade.obstacles().to_vec(),
            barriers: facade.barriers().to_vec(),
        }
    }
}

/// The swarm at one tick.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceFrame {
    pub tick: u64,
    /// Simulated time, seconds.
    pub time_s: f64,
    /// Robots lost to falls so far.
    pub lost: usize,
    /// The live robots.
    pub robots: Vec<TraceRobot>,
    /// Docking links as `[a, b]` with `a < b`.
    pub links: Vec<[u32; 2]>,
}

/// One live robot: `[id, x_m, y_m, heading_rad, tag]`, an array to keep frames short. Position
/// rounded to the millimetre, heading (counter-clockwise from +x) to the milliradian; the tag is
/// the controller's (the behaviour it runs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceRobot(pub u32, pub f64, pub f64, pub f64, pub String);

/// A robot left the simulation, at its last position (metres).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceFall {
    /// The tick after which it was gone.
    pub tick: u64,
    pub robot: u32,
    pub x: f64,
    pub y: f64,
    /// `fell` (lost to a gap) or `killed` (an injected fault).
    pub cause: String,
}

/// One finished decision interval.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceIteration {
    /// 1-based, as in iterations.csv.
    pub iteration: u32,
    /// The last tick of the interval.
    pub tick: u64,
    /// The behaviour the swarm chose for it (`null`: none committed).
    pub chosen: Option<String>,
    /// Share of live robots that committed `chosen`.
    pub agreement: f64,
    /// The most vote rounds any robot took part in.
    pub vote_rounds: u32,
    pub robots_alive: usize,
    /// Robots lost to falls so far.
    pub robots_lost: usize,
    /// The task's figure for the interval, in the header's `metric` unit.
    pub metric: f64,
}

/// The code of a cell that never holds a value (a gap, a drop, under an obstacle).
pub const NO_CELL: u8 = 255;

/// A scalar field over the facade (the dirt map) at one moment: `nx × ny` square cells of
/// `cell_m` from `(x0, y0)`, row by row from the bottom (`y0`) up, left to right within a row.
/// Each cell is one byte in `levels` (base64): `round(254 × value)` for a value in [0, 1], or
/// [`NO_CELL`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceGrid {
    /// What the field is (`dirt`).
    pub name: String,
    /// The iteration after which it was taken (0: the start).
    pub iteration: u32,
    pub tick: u64,
    pub x0: f64,
    pub y0: f64,
    pub cell_m: f64,
    pub nx: usize,
    pub ny: usize,
    pub levels: String,
}

impl TraceGrid {
    /// Encodes `values` (row-major from the bottom row, `None` for cells without a value).
    #[allow(clippy::too_many_arguments)]
    pub fn encode(
        name: &str,
        iteration: u32,
        tick: u64,
        (x0, y0): (f64, f64),
        cell_m: f64,
        (nx, ny): (usize, usize),
        values: impl IntoIterator<Item = Option<f64>>,
    ) -> Self {
        let bytes: Vec<u8> = values
            .into_iter()
            .map(|v| v.map_or(NO_CELL, |v| (v.clamp(0.0, 1.0) * 254.0).round() as u8))
            .collect();
        Self {
            name: name.to_owned(),
            iteration,
            tick,
            x0,
            y0,
            cell_m,
            nx,
            ny,
            levels: STANDARD.encode(bytes),
        }
    }

    /// The cell codes, row-major from the bottom row; `None` if `levels` is not base64.
    pub fn decode(&self) -> Option<Vec<u8>> {
        STANDARD.decode(&self.levels).ok()
    }
}

/// The last line: what the trace holds, so that a cut-short file is told from a whole one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceEnd {
    pub frames: u64,
    pub iterations: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_round_trips_its_levels_and_marks_cells_without_value() {
        let g = TraceGrid::encode(
            "dirt",
            2,
            100,
            (0.0, 0.0),
            0.05,
            (2, 2),
            [Some(1.0), Some(0.0), None, Some(0.5)],
        );
        assert_eq!(g.decode().unwrap(), [254, 0, NO_CELL, 127]);
    }

    #[test]
    fn robots_serialise_as_arrays_and_lines_carry_their_kind() {
        let frame = TraceLine::Frame(TraceFrame {
            tick: 8,
            time_s: 0.256,
            lost: 0,
            robots: vec![TraceRobot(0, 1.5, 2.0, 0.25, "sweeping".into())],
            links: vec![[0, 1]],
        });
        let text = serde_json::to_string(&frame).unwrap();
        assert_eq!(
            text,
            r#"{"kind":"frame","tick":8,"time_s":0.256,"lost":0,"robots":[[0,1.5,2.0,0.25,"sweeping"]],"links":[[0,1]]}"#
        );
        assert_eq!(serde_json::from_str::<TraceLine>(&text).unwrap(), frame);
    }
}
