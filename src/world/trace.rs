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

/// Something that happened. No variant names a rule: a team protocol's own events are
/// [`Event::Protocol`].
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    /// A team protocol paused the agent where it stands (`Ops::pause`, or a sighting the
    /// protocol stops at: MODEL M8.4's hunters stop to sell what they saw).
    Stop { agent: u32 },
    /// An event of a team protocol, which defines and describes it (the negotiation
    /// benchmark's trading: `strategy/negotiation/`). Written like the variants above,
    /// `Kind(field: value, …)`, so it needs no variant of its own here.
    #[serde(untagged)]
    Protocol(ProtocolEvent),
}

/// A value in a protocol event.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Datum {
    /// An agent or task id.
    Id(u32),
    /// An amount (a share, a bid).
    Amount(f64),
    /// Three amounts (prices p1, p2, p3).
    Amounts([f64; 3]),
}

/// How a replay names agents and amounts, for a protocol event's words.
pub struct Naming<'a> {
    pub agent: &'a dyn Fn(u32) -> String,
    pub amount: &'a dyn Fn(f64) -> String,
}

/// An event a team protocol defines: its kind (written as a variant name), its fields' names
/// and values in order (the first is the agent the event is about), and its words.
#[derive(Debug, Clone, Copy)]
pub struct ProtocolEvent {
    pub kind: &'static str,
    pub names: &'static [&'static str],
    /// The values of `names`, in order; those past `names.len()` are unused.
    pub values: [Datum; ProtocolEvent::MAX_FIELDS],
    /// The event in words, for replays.
    pub words: fn(&ProtocolEvent, &Naming<'_>) -> String,
}

impl ProtocolEvent {
    /// The most fields a protocol event has.
    pub const MAX_FIELDS: usize = 4;

    /// The value of the field `name`.
    pub fn get(&self, name: &str) -> Option<Datum> {
        let i = self.names.iter().position(|n| *n == name)?;
        Some(self.values[i])
    }

    /// The id in the field `name` (0 if it holds none: a protocol's own words ask only for
    /// its own fields).
    pub fn id(&self, name: &str) -> u32 {
        match self.get(name) {
            Some(Datum::Id(id)) => id,
            _ => 0,
        }
    }

    /// The amount in the field `name` (NaN if it holds none).
    pub fn amount(&self, name: &str) -> f64 {
        match self.get(name) {
            Some(Datum::Amount(x)) => x,
            _ => f64::NAN,
        }
    }

    /// The three amounts in the field `name` (NaN if it holds none).
    pub fn amounts(&self, name: &str) -> [f64; 3] {
        match self.get(name) {
            Some(Datum::Amounts(x)) => x,
            _ => [f64::NAN; 3],
        }
    }

    fn fields(&self) -> impl Iterator<Item = (&'static str, &Datum)> {
        self.names.iter().copied().zip(&self.values)
    }
}

/// Equal kinds and fields; the words are the kind's.
impl PartialEq for ProtocolEvent {
    fn eq(&self, other: &ProtocolEvent) -> bool {
        self.kind == other.kind && self.fields().eq(other.fields())
    }
}

/// As a struct variant named by its kind: RON writes `Offer(hunter: 0, gatherer: 4, …)`,
/// exactly what a variant `Event::Offer { hunter, gatherer, … }` would.
impl Serialize for ProtocolEvent {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStructVariant;
        let mut v = serializer.serialize_struct_variant("Event", 0, self.kind, self.names.len())?;
        for (name, value) in self.fields() {
            v.serialize_field(name, value)?;
        }
        v.end()
    }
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
            Event::Protocol(p) => match p.values[0] {
                Datum::Id(agent) if !p.names.is_empty() => Some(agent),
                _ => None,
            },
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
            Event::Protocol(p) => p.kind,
        }
    }
}
