//! The library-level suites: golden traces, property tests, the corpora, plots, statistics and
//! paths, one module each, in one test binary — one build and one link of the library instead
//! of fifteen (docs/performance.md, "Build time"). The command-line tests are `tests/cli/`.
//! Two suites stay binaries of their own: `tests/check_corpus.rs`, because insta collects
//! `glob!` failures per process and would blame another test, and `tests/registered_rule.rs`,
//! because it registers a strategy in the process-wide registry, which the other suites
//! would then see.
//! `cargo test --test suite golden_traces::` runs one module.

mod corpus;

mod browser_replay;
mod check_valid;
mod decision_measures;
mod engine_props;
mod extends;
mod fast_paths;
mod fit_optimum;
mod fmt;
mod fuzz_loop;
mod golden_traces;
mod highlight;
mod lang_props;
mod maps_load;
mod paths_scen;
mod plot_svg;
mod stats_reference;
