//! The trace recorder: poses, headings, docking links and each robot's controller tag at a
//! chosen rate, as JSON Lines (one [`TraceFrame`] per recorded tick), for maps and replay viewers.
//!
//! ```text
//! {"tick":0,"time_s":0.0,"lost":0,"robots":[{"id":0,"x":1.0,"y":2.0,"heading":0.5,"tag":"wander"}],"links":[[0,1]]}
//! ```

use std::io::{self, Write};

use serde::{Deserialize, Serialize};

use crate::controller::Controller;
use crate::sim::Simulation;

/// One live robot in a frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceRobot {
    pub id: u32,
    /// Position, metres.
    pub x: f64,
    pub y: f64,
    /// Heading, radians counter-clockwise from +x.
    pub heading: f64,
    /// The controller's [`Controller::tag`].
    pub tag: String,
}

/// One recorded tick.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceFrame {
    pub tick: u64,
    /// Simulated time, seconds.
    pub time_s: f64,
    /// Robots lost to falls so far.
    pub lost: usize,
    pub robots: Vec<TraceRobot>,
    /// Docking links as `[a, b]` with `a < b`.
    pub links: Vec<[u32; 2]>,
}

impl TraceFrame {
    /// The current state of `sim`.
    pub fn capture<C: Controller>(sim: &Simulation<C>) -> Self {
        let robots = sim
            .live_robots()
            .map(|r| TraceRobot {
                id: r.id.0,
                x: r.pose.position.x,
                y: r.pose.position.y,
                heading: r.pose.heading,
                tag: sim
                    .controller(r.id)
                    .map_or_else(String::new, |c| c.tag().to_string()),
            })
            .collect();
        Self {
            tick: sim.tick(),
            time_s: sim.time_s(),
            lost: sim.lost_count(),
            robots,
            links: sim.links().map(|(a, b)| [a.0, b.0]).collect(),
        }
    }
}

/// Writes a frame every `every_ticks` ticks to a writer.
pub struct TraceRecorder<W: Write> {
    writer: W,
    every_ticks: u64,
    frames: u64,
}

impl<W: Write> TraceRecorder<W> {
    /// Records ticks that are multiples of `every_ticks` (0 is taken as 1).
    pub fn new(writer: W, every_ticks: u64) -> Self {
        Self {
            writer,
            every_ticks: every_ticks.max(1),
            frames: 0,
        }
    }

    /// Writes a frame if the simulation's current tick is due.
    pub fn record<C: Controller>(&mut self, sim: &Simulation<C>) -> io::Result<()> {
        if !sim.tick().is_multiple_of(self.every_ticks) {
            return Ok(());
        }
        serde_json::to_writer(&mut self.writer, &TraceFrame::capture(sim))?;
        self.writer.write_all(b"\n")?;
        self.frames += 1;
        Ok(())
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Flushes and returns the writer.
    pub fn finish(mut self) -> io::Result<W> {
        self.writer.flush()?;
        Ok(self.writer)
    }
}
