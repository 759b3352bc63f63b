//! Writing a trace as the run goes: the header and frame 0 when it starts, a frame on every due
//! tick, a fall record when a robot leaves, an iteration record (and the domain's grids) after
//! each interval, the end record when it is done.

use std::io::{self, Write};

use serde::Serialize;

use super::record::{
    TraceEnd, TraceFall, TraceFrame, TraceGrid, TraceHeader, TraceIteration, TraceLine,
    TraceMetric, TraceRobot,
};
use super::{FORMAT, VERSION};
use crate::robot::hyper::SwarmObjective;
use crate::run::{IterationRecord, SwarmRun};
use crate::sim::Simulation;
use crate::sim::controller::{Controller, RobotId};

/// Where a run streams its trace, and how often it records a frame.
pub struct TraceTo<'a> {
    pub writer: &'a mut dyn Write,
    /// Ticks between frames (0 is taken as 1).
    pub every_ticks: u64,
}

/// What the domain says about its run, for the header.
#[derive(Clone, Debug)]
pub struct RunLabel {
    /// `cleaning` or `rendezvous`.
    pub domain: String,
    pub layout: String,
    pub seed: u64,
    pub metric: TraceMetric,
}

impl TraceHeader {
    /// The header of a trace of `sim` (which has not stepped yet) for a run of `iterations`
    /// intervals of `iteration_ticks`, a frame every `every_ticks` ticks (0 is taken as 1).
    pub fn new<C: Controller>(
        sim: &Simulation<C>,
        label: RunLabel,
        (iteration_ticks, iterations): (u64, u32),
        behaviours: Vec<String>,
        every_ticks: u64,
    ) -> Self {
        Self {
            format: FORMAT.to_owned(),
            version: VERSION,
            domain: label.domain,
            layout: label.layout,
            seed: label.seed,
            robots: sim.robot_count(),
            robot_radius_m: sim.params().radius_m,
            tick_s: sim.config().tick_s,
            iteration_ticks,
            iterations,
            frame_every_ticks: every_ticks.max(1),
            behaviours,
            metric: label.metric,
            facade: sim.facade().into(),
        }
    }

    /// The header of `run`'s trace (before its first tick).
    pub fn of_run<O: SwarmObjective>(run: &SwarmRun<O>, label: RunLabel, every_ticks: u64) -> Self {
        let config = run.config();
        Self::new(
            run.simulation(),
            label,
            (config.ticks_per_interval(), config.iterations),
            config.repository.names().map(str::to_owned).collect(),
            every_ticks,
        )
    }
}

/// Streams one run's trace to `writer`. Between frames it keeps only each robot's last
/// position (to say where a robot fell), so its memory does not grow with the run.
pub struct TraceWriter<W: Write> {
    writer: W,
    every_ticks: u64,
    frames: u64,
    iterations: u32,
    /// Each robot's position at the last tick it was alive (`None` once it has left).
    last_seen: Vec<Option<(f64, f64)>>,
    lost_seen: usize,
}

impl<W: Write> TraceWriter<W> {
    /// Writes `header` and frame 0 of `sim`, which has not stepped yet; frames then follow
    /// every `header.frame_every_ticks` ticks (0 is taken as 1).
    pub fn start<C: Controller>(
        writer: W,
        header: TraceHeader,
        sim: &Simulation<C>,
    ) -> io::Result<Self> {
        let mut trace = Self {
            writer,
            every_ticks: header.frame_every_ticks.max(1),
            frames: 0,
            iterations: 0,
            last_seen: vec![None; sim.robot_count()],
            lost_seen: sim.lost_count(),
        };
        trace.line(&TraceLine::Header(header))?;
        trace.tick(sim)?;
        Ok(trace)
    }

    /// Called after every tick: records the robots that left since the last call, and a frame
    /// if the tick is due.
    pub fn tick<C: Controller>(&mut self, sim: &Simulation<C>) -> io::Result<()> {
        let mut newly_lost = sim.lost_count().saturating_sub(self.lost_seen);
        self.lost_seen = sim.lost_count();
        for i in 0..self.last_seen.len() {
            match (sim.robot(RobotId(i as u32)), self.last_seen[i]) {
                (Some(r), _) => self.last_seen[i] = Some((r.pose.position.x, r.pose.position.y)),
                (None, Some((x, y))) => {
                    self.last_seen[i] = None;
                    // Falls and kills in one tick cannot be told apart; falls are named first.
                    let cause = if newly_lost > 0 { "fell" } else { "killed" };
                    newly_lost = newly_lost.saturating_sub(1);
                    self.line(&TraceLine::Fall(TraceFall {
                        tick: sim.tick(),
                        robot: i as u32,
                        x: millis(x),
                        y: millis(y),
                        cause: cause.to_owned(),
                    }))?;
                }
                (None, None) => {}
            }
        }
        if sim.tick().is_multiple_of(self.every_ticks) {
            self.line(&TraceLine::Frame(frame(sim)))?;
            self.frames += 1;
        }
        Ok(())
    }

    /// Records a finished interval, with the task's `metric` for it.
    pub fn iteration<C: Controller>(
        &mut self,
        record: &IterationRecord,
        metric: f64,
        sim: &Simulation<C>,
    ) -> io::Result<()> {
        self.iterations += 1;
        self.line(&TraceLine::Iteration(TraceIteration {
            iteration: record.iteration + 1,
            tick: sim.tick(),
            chosen: record.chosen.clone(),
            agreement: record.agreement,
            vote_rounds: record.vote_rounds,
            robots_alive: record.robots_alive,
            robots_lost: record.robots_lost,
            metric,
        }))
    }

    /// Records a snapshot of a domain's field (the dirt map).
    pub fn grid(&mut self, grid: TraceGrid) -> io::Result<()> {
        self.line(&TraceLine::Grid(grid))
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Writes the end record, flushes and returns the writer.
    pub fn finish(mut self) -> io::Result<W> {
        let end = TraceEnd {
            frames: self.frames,
            iterations: self.iterations,
        };
        self.line(&TraceLine::End(end))?;
        self.writer.flush()?;
        Ok(self.writer)
    }

    fn line(&mut self, line: &impl Serialize) -> io::Result<()> {
        serde_json::to_writer(&mut self.writer, line)?;
        self.writer.write_all(b"\n")
    }
}

/// The live robots and links of `sim`, rounded as [`TraceRobot`] says.
fn frame<C: Controller>(sim: &Simulation<C>) -> TraceFrame {
    let robots = sim
        .live_robots()
        .map(|r| {
            let tag = sim.controller(r.id).map_or("", |c| c.tag());
            TraceRobot(
                r.id.0,
                millis(r.pose.position.x),
                millis(r.pose.position.y),
                millis(r.pose.heading),
                tag.to_owned(),
            )
        })
        .collect();
    TraceFrame {
        tick: sim.tick(),
        time_s: sim.time_s(),
        lost: sim.lost_count(),
        robots,
        links: sim.links().map(|(a, b)| [a.0, b.0]).collect(),
    }
}

/// Rounded to three decimals (millimetres, milliradians).
fn millis(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}
