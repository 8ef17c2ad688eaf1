//! The `hgsim` binary: parses flags and calls the library's commands (`hgsim::app`).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use hgsim::app::{self, Exit, Io};

#[derive(Parser)]
#[command(
    name = "hgsim",
    version,
    about = "Simulate hunter-and-gatherer multirobot missions"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Parse and validate scenario files (LANGUAGE L3).
    Check {
        /// Scenario files (`.hgs`).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print each scenario with every default filled in.
        #[arg(long)]
        explain: bool,
    },
    /// Print facts about a map: size, free cells, connected regions, a distance.
    Map {
        /// A MovingAI `.map` file or a `.hgs` scenario.
        file: PathBuf,
        /// Move model for regions and distances (default: the scenario's, or 8 for `.map`).
        #[arg(long, value_parser = ["4", "8"])]
        moves: Option<String>,
        /// Shortest path length between two cells, written `X,Y X,Y`.
        #[arg(long, num_args = 2, value_names = ["X,Y", "X,Y"])]
        distance: Option<Vec<String>>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut stdout = std::io::stdout().lock();
    let mut stderr = std::io::stderr().lock();
    let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let mut io = Io {
        stdout: &mut stdout,
        stderr: &mut stderr,
        color,
    };
    let exit = match cli.command {
        Command::Check { files, explain } => {
            app::check::execute(&app::check::CheckOptions { files, explain }, &mut io)
        }
        Command::Map {
            file,
            moves,
            distance,
        } => app::map::execute(
            &app::map::MapOptions {
                file,
                moves,
                distance,
            },
            &mut io,
        ),
    };
    ExitCode::from(match exit {
        Exit::Ok => 0,
        Exit::Invalid => 1,
        Exit::Failed => 2,
    })
}
