//! The command-line tests: black-box runs of the `hgsim` binary, one module per command,
//! in one test binary (one build and one link instead of eleven; see docs/performance.md,
//! "Build time") with a small shared harness.

mod harness;

mod check;
mod completions;
mod experiment;
mod fit;
mod hostile_input;
mod hostile_recorders;
mod lsp;
mod map;
mod render;
mod replay;
mod run;
mod slurm;
mod streams;
mod terminal;
mod trace;
