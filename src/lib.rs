//! hgsim: an event-driven simulator of the hunter-and-gatherer scheme for multirobot
//! exploration and task allocation (Dadvar et al., Complexity 2021).
//!
//! Layers, each importing only from those above it in this list:
//! - [`diagnostic`]: problems with their source locations, rendered through miette;
//! - [`model`]: plain scenario data with every default filled in;
//! - [`lang`]: the `.hgs` language (grammar, syntax tree, lowering into [`model`]) and map files;
//! - [`kernel`]: the discrete-event kernel (integer ticks, FIFO ties, keyed events, sinks);
//! - [`world`]: the board, sensing, paths, tasks and agents running on the kernel;
//! - [`strategy`]: the decision rules, one module each behind one trait;
//! - [`experiment`]: runs, seeds, statistics and sweeps;
//! - [`report`]: text, JSON, RON and CSV reports;
//! - [`lsp`]: the language server for editors (diagnostics, hover, completion, formatting);
//! - [`app`]: the commands of the `hgsim` binary, as library functions.

pub mod app;
pub mod diagnostic;
pub mod experiment;
pub mod kernel;
pub mod lang;
pub mod lsp;
pub mod model;
pub mod report;
pub mod rng;
pub mod strategy;
pub mod world;
