//! `hgsim lsp`: the language server ([`crate::lsp`]) on standard input and output.

use super::{Exit, Io};

/// Serves one editor session until it says `exit` or closes standard input. Standard output
/// carries the protocol; problems with the connection itself go to standard error.
pub fn execute(io: &mut Io) -> Exit {
    let mut stdin = std::io::stdin().lock();
    match crate::lsp::serve(&mut stdin, &mut io.stdout) {
        Ok(()) => Exit::Ok,
        Err(e) => {
            let _ = writeln!(io.stderr, "error: hgsim lsp: {e}");
            Exit::Failed
        }
    }
}
