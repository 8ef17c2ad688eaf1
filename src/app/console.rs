//! The process's standard streams as the commands see them: data on standard output,
//! messages on standard error, and `-` as a file name meaning standard output.
//!
//! Neither stream is locked for longer than one write: a progress bar's drawing thread
//! writes to standard error too, and holding `stderr().lock()` for the whole program made it
//! block forever (and the command with it) on a terminal. Each stream remembers its first
//! write error, so that a full disk behind `> file` is an I/O error (exit 2) rather than a
//! silent success; a closed pipe (`| head`) is not an error.

use std::io::{self, Write};
use std::path::Path;

use super::output::Pending;
use super::Io;

/// A standard stream that records its first write error.
pub struct Tracked<W: Write> {
    inner: W,
    error: Option<io::Error>,
}

impl<W: Write> Tracked<W> {
    pub fn new(inner: W) -> Tracked<W> {
        Tracked { inner, error: None }
    }

    /// Flushes, then returns the first error other than a closed pipe, if any.
    pub fn finish(mut self) -> Result<(), io::Error> {
        let _ = self.flush();
        match self.error {
            Some(e) if e.kind() != io::ErrorKind::BrokenPipe => Err(e),
            _ => Ok(()),
        }
    }

    fn note<T>(&mut self, result: io::Result<T>) -> io::Result<T> {
        if let Err(e) = &result {
            if self.error.is_none() {
                self.error = Some(io::Error::new(e.kind(), e.to_string()));
            }
        }
        result
    }
}

impl<W: Write> Write for Tracked<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.error.is_some() {
            // After a failure nothing more reaches the stream: a half-written report is
            // not made worse by a later line that happens to fit.
            return Err(io::Error::other("an earlier write failed"));
        }
        let r = self.inner.write(buf);
        self.note(r)
    }

    fn flush(&mut self) -> io::Result<()> {
        if self.error.is_some() {
            return Ok(());
        }
        let r = self.inner.flush();
        self.note(r)
    }
}

/// `-` names standard output wherever a command takes an output file.
pub(crate) fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// An output path for messages: `-` is "standard output".
pub fn describe(path: &Path) -> String {
    if is_stdout(path) {
        "standard output".to_string()
    } else {
        path.display().to_string()
    }
}

/// Where a command's data goes: a file written whole or not at all, or standard output.
pub(crate) enum Destination {
    File(Pending),
    Stdout,
}

impl Destination {
    /// Reserves `path` (before any work, so that an unwritable path fails at once); `-` is
    /// standard output.
    pub(crate) fn reserve(path: &Path) -> io::Result<Destination> {
        if is_stdout(path) {
            Ok(Destination::Stdout)
        } else {
            Pending::create(path).map(Destination::File)
        }
    }

    /// What to call it in messages.
    pub fn describe(&self) -> String {
        match self {
            Destination::File(p) => describe(p.path()),
            Destination::Stdout => describe(Path::new("-")),
        }
    }

    /// Writes the whole of `bytes`. A file is only renamed into place by [`Self::commit`].
    pub fn write(&mut self, bytes: &[u8], io: &mut Io) -> io::Result<()> {
        match self {
            Destination::File(p) => p.write(bytes),
            Destination::Stdout => io.stdout.write_all(bytes),
        }
    }

    /// Puts a file in place; standard output has nothing left to do.
    pub fn commit(self) -> io::Result<()> {
        match self {
            Destination::File(p) => p.commit(),
            Destination::Stdout => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Full;
    impl Write for Full {
        fn write(&mut self, _: &[u8]) -> io::Result<usize> {
            Err(io::Error::new(io::ErrorKind::StorageFull, "no space left"))
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    struct Closed;
    impl Write for Closed {
        fn write(&mut self, _: &[u8]) -> io::Result<usize> {
            Err(io::Error::new(io::ErrorKind::BrokenPipe, "closed"))
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_failed_write_is_remembered_even_when_the_caller_ignores_it() {
        let mut s = Tracked::new(Full);
        let _ = writeln!(s, "ignored, as the commands' messages are");
        let e = s.finish().unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::StorageFull);
    }

    #[test]
    fn a_closed_pipe_is_not_an_error() {
        let mut s = Tracked::new(Closed);
        let _ = writeln!(s, "x");
        assert!(s.finish().is_ok());
    }

    #[test]
    fn writes_that_succeed_leave_no_error() {
        let mut s = Tracked::new(Vec::new());
        writeln!(s, "data").unwrap();
        assert_eq!(s.inner, b"data\n");
        assert!(s.finish().is_ok());
    }
}
