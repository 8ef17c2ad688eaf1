//! `hgsim completions SHELL` and `hgsim man` (issue 15 item 5): shell completion scripts and
//! a roff man page, generated from the binary's own clap definition so that they cannot
//! drift from the flags.

use clap_complete::Shell;

use super::{Exit, Io};

/// Writes `command`'s completion script for `shell` (install lines in the README).
pub fn completions(shell: Shell, command: &mut clap::Command, io: &mut Io) -> Exit {
    let name = command.get_name().to_string();
    clap_complete::generate(shell, command, name, io.stdout);
    Exit::Ok
}

/// Writes `command`'s man page (section 1, roff), its subcommands listed in it.
pub fn man(command: clap::Command, io: &mut Io) -> Exit {
    match clap_mangen::Man::new(command).render(io.stdout) {
        Ok(()) => Exit::Ok,
        Err(e) => {
            let _ = writeln!(io.stderr, "error: cannot write the man page: {e}");
            Exit::Failed
        }
    }
}
