//! Experiments: runs, seeds, sweeps and the statistics that compare them.
//!
//! - [`plan`]: an experiment block's points, the scenario of each, and its units of work;
//! - [`shard`]: which units a shard `I/N` runs;
//! - [`journal`]: finished runs as append-only JSON lines, read back whole after a kill;
//! - [`runner`]: a scenario's runs in parallel, in run order whatever the thread count;
//! - [`fit`]: a quadratic response surface over one or two swept parameters, its optimum and
//!   a bootstrap confidence region for it (nalgebra least squares);
//! - [`stats`]: summaries with 95% intervals, one-way ANOVA for a team's fairness (MODEL M7.3)
//!   and paired or Welch t-tests for comparisons over runs (MODEL M7.4).

pub mod fit;
pub mod journal;
pub mod plan;
pub mod runner;
pub mod shard;
pub mod stats;
