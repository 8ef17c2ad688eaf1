//! The events a mission reports through its sink, as traces record them (LANGUAGE L4.3).
//!
//! Traces hold no wall-clock data: only simulated ticks and model facts, so the same scenario
//! and seed give the same trace byte for byte (MODEL M7.2).

use serde::{Deserialize, Serialize};

use crate::model::{Grid, Role};

/// A cell as `(x, y)`, the way users write points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Xy(pub u32, pub u32);

impl Xy {
    pub fn of(grid: &Grid, cell: u32) -> Xy {
        Xy(cell % grid.width(), cell / grid.width())
    }

    pub fn index(self, width: u32) -> u32 {
        self.1 * width + self.0
    }
}

/// A job as the trace names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum JobRef {
    Frontier(Xy),
    Task(u32),
}

/// Certainty or uncertainty profit margin (MODEL M4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Margin {
    Cpm,
    Upm,
}

/// One candidate a decision weighed (recorded only when the sink asks for detail).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    pub job: JobRef,
    pub margin: Margin,
    pub distance: f64,
    pub gain: f64,
}

/// Something that happened.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Event {
    /// An agent placed at time 0 (MODEL M9.2).
    Place { agent: u32, team: Role, cell: Xy },
    /// A task placed at time 0 (MODEL M3.1).
    Task { task: u32, cell: Xy },
    /// A task placed to replace a gathered one (MODEL M3.4).
    Spawn { task: u32, cell: Xy },
    /// Tasks seen for the first time by one sensing appear on the board (MODEL M3.2, M9.3).
    Detect { hunter: u32, tasks: Vec<u32> },
    /// An agent chose a job (MODEL M4.7).
    Decide {
        agent: u32,
        job: JobRef,
        margin: Margin,
        distance: f64,
        gain: f64,
        /// The agent that held the job before, when this decision took it over (M4.4).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        took_from: Option<u32>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        candidates: Option<Vec<Candidate>>,
    },
    /// A random walker started a flight (MODEL M8.2): `steps` steps in direction `(dx, dy)`.
    Flight {
        agent: u32,
        dx: i32,
        dy: i32,
        steps: u32,
    },
    /// An agent found nothing to select (MODEL M5.7).
    Idle { agent: u32 },
    /// An idle agent woken by a board change (MODEL M5.7).
    Wake { agent: u32 },
    /// An agent completed a step.
    Arrive { agent: u32, cell: Xy },
    /// A pending job came within the holder's certainty radius (MODEL M5.2).
    Lock { agent: u32, job: JobRef },
    /// A job was taken over by another agent; its former holder noticed (MODEL M5.2).
    Lost { agent: u32, job: JobRef },
    /// A frontier job stopped being a frontier (MODEL M5.2, M9.8).
    Done { agent: u32, job: JobRef },
    /// A job with no path any more was given up (MODEL M5.5).
    Release { agent: u32, job: JobRef },
    /// A gatherer gathered a task (MODEL M3.3).
    Gather { agent: u32, task: u32 },
    /// An agent found a true obstacle on its next step and marked it (MODEL M9.6).
    Bump { agent: u32, cell: Xy },
    /// A known cell decayed back to unknown (MODEL M3.5).
    Decay { cell: Xy },
    /// Negotiation (MODEL M8.4): a hunter stopped because its sensing saw new tasks.
    Stop { agent: u32 },
    /// A hunter posted a task with its prices p1, p2, p3.
    Post {
        hunter: u32,
        task: u32,
        prices: [f64; 3],
    },
    /// A gatherer signalled readiness for a posted task.
    Ready { gatherer: u32, task: u32 },
    /// A hunter offered a gatherer the share `share` of I_ex.
    Offer {
        hunter: u32,
        gatherer: u32,
        task: u32,
        share: f64,
    },
    /// The gatherer accepted the offer: the task joins its queue.
    Accept {
        gatherer: u32,
        task: u32,
        share: f64,
    },
    /// The gatherer refused the offer.
    Refuse { gatherer: u32, task: u32 },
    /// A gatherer's bid in an auction (the share it leaves the hunter).
    Bid { gatherer: u32, task: u32, bid: f64 },
    /// The hunter took the highest bid: the task joins the winner's queue.
    Award {
        hunter: u32,
        gatherer: u32,
        task: u32,
        bid: f64,
    },
    /// The hunter gave the task up (it could not price it, or waited too long); the task is
    /// undetected again for the other hunters.
    Abandon { hunter: u32, task: u32 },
}

impl Event {
    /// The agent the event is about (the hunter, for a detection), if any.
    pub fn agent(&self) -> Option<u32> {
        match self {
            Event::Place { agent, .. }
            | Event::Decide { agent, .. }
            | Event::Flight { agent, .. }
            | Event::Idle { agent }
            | Event::Wake { agent }
            | Event::Arrive { agent, .. }
            | Event::Lock { agent, .. }
            | Event::Lost { agent, .. }
            | Event::Done { agent, .. }
            | Event::Release { agent, .. }
            | Event::Gather { agent, .. }
            | Event::Bump { agent, .. } => Some(*agent),
            Event::Detect { hunter, .. } => Some(*hunter),
            Event::Stop { agent } => Some(*agent),
            Event::Post { hunter, .. }
            | Event::Offer { hunter, .. }
            | Event::Award { hunter, .. }
            | Event::Abandon { hunter, .. } => Some(*hunter),
            Event::Ready { gatherer, .. }
            | Event::Accept { gatherer, .. }
            | Event::Refuse { gatherer, .. }
            | Event::Bid { gatherer, .. } => Some(*gatherer),
            Event::Task { .. } | Event::Spawn { .. } | Event::Decay { .. } => None,
        }
    }

    /// The event's kind, as a short word (the RON variant name).
    pub fn kind(&self) -> &'static str {
        match self {
            Event::Place { .. } => "Place",
            Event::Task { .. } => "Task",
            Event::Spawn { .. } => "Spawn",
            Event::Detect { .. } => "Detect",
            Event::Decide { .. } => "Decide",
            Event::Flight { .. } => "Flight",
            Event::Idle { .. } => "Idle",
            Event::Wake { .. } => "Wake",
            Event::Arrive { .. } => "Arrive",
            Event::Lock { .. } => "Lock",
            Event::Lost { .. } => "Lost",
            Event::Done { .. } => "Done",
            Event::Release { .. } => "Release",
            Event::Gather { .. } => "Gather",
            Event::Bump { .. } => "Bump",
            Event::Decay { .. } => "Decay",
            Event::Stop { .. } => "Stop",
            Event::Post { .. } => "Post",
            Event::Ready { .. } => "Ready",
            Event::Offer { .. } => "Offer",
            Event::Accept { .. } => "Accept",
            Event::Refuse { .. } => "Refuse",
            Event::Bid { .. } => "Bid",
            Event::Award { .. } => "Award",
            Event::Abandon { .. } => "Abandon",
        }
    }
}
