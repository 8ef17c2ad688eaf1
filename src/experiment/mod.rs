//! Experiments: runs, seeds, sweeps and the statistics that compare them.
//!
//! - [`runner`]: a scenario's runs in parallel, in run order whatever the thread count;
//! - [`stats`]: summaries with 95% intervals, one-way ANOVA for a team's fairness (MODEL M7.3)
//!   and paired or Welch t-tests for comparisons over runs (MODEL M7.4).

pub mod runner;
pub mod stats;
