//! hgsim: an event-driven simulator of the hunter-and-gatherer scheme for multirobot
//! exploration and task allocation (Dadvar et al., Complexity 2021).
//!
//! Layers, each importing only from those above it in this list:
//! - [`diagnostic`]: problems with their source locations, rendered through miette;
//! - [`model`]: plain scenario data with every default filled in;
//! - [`lang`]: the `.hgs` language (grammar, syntax tree, lowering into [`model`]) and map files;
//! - [`kernel`]: the discrete-event kernel (integer ticks, FIFO ties, keyed events, sinks);
//! - [`world`]: the board, sensing, paths, tasks and agents running on the kernel;
//! - [`strategy`]: every rule, one module each behind the engine's two hooks (a per-agent
//!   [`world::decision::Strategy`], a team-level [`world::TeamProtocol`]), and their table;
//! - [`experiment`]: runs, seeds, statistics and sweeps;
//! - [`report`]: text, JSON, RON and CSV reports;
//! - [`lsp`]: the language server for editors (diagnostics, hover, completion, formatting);
//! - [`app`]: the commands of the `hgsim` binary, as library functions.
//!
//! A mission from Rust: check a scenario (problems come back as [`diagnostic::Diagnostic`]s,
//! never as panics), change a setting the way `--set` does, run one mission and read its
//! measures (MODEL M6). Every setting and its path is listed in
//! [`model::settings::SETTINGS`]; the rules are in `docs/model.md`. A rule of your own is a
//! `Strategy` registered by name with [`strategy::registry::register`], after which scenario
//! files may name it (`examples/custom_strategy.rs`). What is `pub` is this API and what it
//! reaches (scenario data, the syntax tree for editor tooling, the decision context and the
//! protocol operations a rule of your own uses, reports); the engine's mechanics are
//! `pub(crate)`.
//!
//! ```
//! use hgsim::diagnostic::SourceFile;
//! use hgsim::kernel::NullSink;
//!
//! let text = r#"scenario "tiny" {
//!     horizon 200
//!     map { size 16 x 16  wall (8, 0) to (8, 10) }
//!     tasks { count 3 }
//!     hunters { count 2 }
//!     gatherers { count 1 }
//! }"#;
//! let checked = hgsim::lang::check_source(SourceFile::new("tiny.hgs", text), ".".as_ref());
//! let mut scenario = checked.scenario.expect("the scenario checks");
//! hgsim::lang::apply_set(&mut scenario, "gatherers.μ=0.6").expect("a valid setting");
//!
//! let outcome = hgsim::experiment::runner::run_one(&scenario, 0, &mut NullSink).unwrap();
//! assert_eq!(outcome.agents.len(), 3);
//! // The same scenario, seed and run give the same mission (MODEL M7.2).
//! let again = hgsim::experiment::runner::run_one(&scenario, 0, &mut NullSink).unwrap();
//! assert_eq!(outcome.eta_total, again.eta_total);
//! println!("η_t = {:?} over C_t = {:.1}", outcome.eta_total, outcome.cost_total);
//! ```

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
