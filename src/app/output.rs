//! Writing output files whole or not at all (LANGUAGE L4.7).

use std::io::Write;
use std::path::Path;

/// Writes `contents` to `path` through a temporary file in the same directory and a rename,
/// so that the file is either the old one or the whole new one, never a part. On error no
/// temporary file is left behind. A path that names a device or a pipe (`/dev/stdout`) is
/// written in place instead, since renaming onto it would replace it.
pub(crate) fn write_whole(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let mut pending = Pending::create(path)?;
    pending.write(contents)?;
    pending.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_files_and_leaves_nothing_on_failure() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.json");
        write_whole(&p, b"{}").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"{}");
        let bad = dir.path().join("missing-dir").join("out.json");
        assert!(write_whole(&bad, b"x").is_err());
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporary file left"
        );
    }
}

/// An output file reserved before the work that fills it: its temporary file is created at
/// once (so an unwritable path fails before any work), [`Pending::write`] (or its
/// [`Write`] implementation, for output streamed as it is made) fills it, and
/// [`Pending::commit`] renames it into place. Dropped without a commit, it leaves nothing
/// behind. Committing several pending files after all are written keeps a command's outputs
/// whole together: none is renamed into place unless every one was written.
///
/// The temporary file is made by `tempfile` with `O_CREAT | O_EXCL` and a random name, so a
/// symlink or file planted in a shared directory under a predictable name is never followed
/// or truncated (issue 12). An existing destination is replaced only if this user could
/// have written it.
#[derive(Debug)]
pub struct Pending {
    path: std::path::PathBuf,
    /// Where the rename goes: the path itself, or the regular file a symlink points to
    /// (so that the link stays a link).
    target: std::path::PathBuf,
    sink: Destination,
}

#[derive(Debug)]
enum Destination {
    /// A regular file: a temporary file beside the target, renamed onto it at the commit.
    Temporary(std::io::BufWriter<tempfile::NamedTempFile>),
    /// Devices and pipes cannot be replaced by a rename: their bytes wait in memory and are
    /// written at the commit, after all the work has succeeded — up to
    /// [`DEVICE_BUFFER`] bytes, past which they are written as they come (a stream of
    /// gigabytes to `/dev/stdout` must not be held in memory).
    Device {
        file: std::fs::File,
        buffer: Vec<u8>,
        streaming: bool,
    },
    /// Committed or failed: nothing left to do.
    Done,
}

/// How many bytes for a device or pipe are held back until the commit.
pub const DEVICE_BUFFER: usize = 64 << 20;

impl Pending {
    /// Reserves `path`.
    pub fn create(path: &Path) -> std::io::Result<Pending> {
        if path.is_dir() {
            return Err(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "is a directory",
            ));
        }
        if let Ok(meta) = std::fs::metadata(path) {
            if !meta.is_file() {
                // Fails now, before any work, when the device cannot be opened.
                let file = std::fs::File::options().write(true).open(path)?;
                return Ok(Pending {
                    path: path.to_path_buf(),
                    target: path.to_path_buf(),
                    sink: Destination::Device {
                        file,
                        buffer: Vec::new(),
                        streaming: false,
                    },
                });
            }
        }
        let target = match std::fs::symlink_metadata(path) {
            Ok(m) if m.file_type().is_symlink() => std::fs::canonicalize(path)?,
            _ => path.to_path_buf(),
        };
        refuse_unwritable(&target)?;
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let name = target.file_name().ok_or_else(|| {
            std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name")
        })?;
        let prefix = format!(".{}.", name.to_string_lossy());
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // Made as `File::create` would make it (0666 less the umask), not tempfile's 0600:
        // an output file is for others to read as before.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let tmp = builder.tempfile_in(dir)?;
        Ok(Pending {
            path: path.to_path_buf(),
            target,
            sink: Destination::Temporary(std::io::BufWriter::new(tmp)),
        })
    }

    /// Writes the contents to the temporary file (not yet in place).
    pub fn write(&mut self, contents: &[u8]) -> std::io::Result<()> {
        self.write_all(contents)
    }

    /// Moves the written file into place.
    pub fn commit(mut self) -> std::io::Result<()> {
        match std::mem::replace(&mut self.sink, Destination::Done) {
            Destination::Temporary(writer) => {
                let tmp = writer.into_inner().map_err(|e| e.into_error())?;
                tmp.as_file().sync_all()?;
                // Checked again: the destination may have appeared since the reservation.
                refuse_unwritable(&self.target)?;
                tmp.persist(&self.target).map(drop).map_err(|e| e.error)
            }
            Destination::Device {
                mut file, buffer, ..
            } => {
                file.write_all(&buffer)?;
                file.flush()
            }
            Destination::Done => Ok(()),
        }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Write for Pending {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.sink {
            Destination::Temporary(w) => w.write(buf),
            Destination::Device {
                file,
                buffer,
                streaming,
            } => {
                if !*streaming && buffer.len() + buf.len() > DEVICE_BUFFER {
                    file.write_all(buffer)?;
                    *buffer = Vec::new();
                    *streaming = true;
                }
                if *streaming {
                    file.write(buf)
                } else {
                    buffer.extend_from_slice(buf);
                    Ok(buf.len())
                }
            }
            Destination::Done => Err(std::io::Error::other("already committed")),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.sink {
            Destination::Temporary(w) => w.flush(),
            Destination::Device {
                file, streaming, ..
            } if *streaming => file.flush(),
            _ => Ok(()),
        }
    }
}

/// Refuses to replace an existing file that this user could not have written (opening it
/// for writing, without truncating, is the test the system itself would apply): a rename
/// needs only the directory to be writable, so without this a planted symlink could make
/// hgsim replace another user's file.
fn refuse_unwritable(target: &Path) -> std::io::Result<()> {
    match std::fs::File::options().write(true).open(target) {
        Ok(_) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(std::io::Error::new(
            e.kind(),
            format!("{e}; an existing file that cannot be written is not replaced"),
        )),
    }
}

#[cfg(test)]
mod pending_tests {
    use super::*;

    #[test]
    fn pending_files_appear_only_when_committed() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.txt");
        let mut p = Pending::create(&a).unwrap();
        p.write(b"hello").unwrap();
        assert!(!a.exists(), "not in place before the commit");
        p.commit().unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"hello");
        let b = dir.path().join("b.txt");
        drop(Pending::create(&b).unwrap());
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "a dropped reservation leaves nothing"
        );
        assert!(
            Pending::create(dir.path()).is_err(),
            "a directory is not a file"
        );
        assert!(Pending::create(&dir.path().join("no/such/dir/x")).is_err());
    }

    /// Regression: `--out /dev/stdout` once renamed a temporary file onto `/dev/stdout`,
    /// replacing the device link with a regular file.
    #[cfg(unix)]
    #[test]
    fn devices_are_written_in_place_and_symlinks_stay_links() {
        let null = Path::new("/dev/null");
        write_whole(null, b"discarded").unwrap();
        assert!(
            !std::fs::metadata(null).unwrap().is_file(),
            "still a device"
        );

        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.txt");
        std::fs::write(&real, b"old").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_whole(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(&real).unwrap(), b"new");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    }
}

#[cfg(test)]
mod hostile_tests {
    use super::*;

    /// Regression (issue 12): the pending file was `.NAME.PID.tmp`, opened with
    /// `File::create`, so a symlink planted under that name made hgsim truncate and
    /// overwrite whatever it pointed to.
    #[cfg(unix)]
    #[test]
    fn a_symlink_planted_at_the_temporary_name_is_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim.txt");
        std::fs::write(&victim, b"precious").unwrap();
        let planted = dir
            .path()
            .join(format!(".out.json.{}.tmp", std::process::id()));
        std::os::unix::fs::symlink(&victim, &planted).unwrap();
        let out = dir.path().join("out.json");
        write_whole(&out, b"{}").unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
        assert_eq!(std::fs::read(&out).unwrap(), b"{}");
        assert!(std::fs::symlink_metadata(&planted)
            .unwrap()
            .file_type()
            .is_symlink());
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 3, "no temporary file left: {names:?}");
    }

    /// Regression (issue 12): a destination this user cannot write (here made immutable,
    /// which even root cannot write) was only found out at the rename, after all the work;
    /// now the reservation refuses it, and says why.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_destination_that_cannot_be_written_is_refused_before_any_work() {
        let dir = tempfile::tempdir().unwrap();
        let locked = dir.path().join("locked.txt");
        std::fs::write(&locked, b"theirs").unwrap();
        let chattr = |flag: &str| {
            std::process::Command::new("chattr")
                .arg(flag)
                .arg(&locked)
                .status()
                .is_ok_and(|s| s.success())
        };
        let immutable = chattr("+i");
        if !immutable {
            // Without chattr, a read-only file is unwritable for anyone but root.
            let mut perms = std::fs::metadata(&locked).unwrap().permissions();
            perms.set_readonly(true);
            std::fs::set_permissions(&locked, perms).unwrap();
            if std::fs::File::options().write(true).open(&locked).is_ok() {
                eprintln!("skipped: cannot make a file unwritable here");
                return;
            }
        }
        let link = dir.path().join("out.txt");
        std::os::unix::fs::symlink(&locked, &link).unwrap();
        let refused = Pending::create(&link).unwrap_err();
        let direct = Pending::create(&locked).unwrap_err();
        if immutable {
            chattr("-i");
        }
        assert!(
            refused
                .to_string()
                .contains("cannot be written is not replaced"),
            "{refused}"
        );
        assert!(direct.to_string().contains("not replaced"), "{direct}");
        assert_eq!(std::fs::read(&locked).unwrap(), b"theirs");
    }

    #[test]
    fn streamed_writes_land_whole_at_the_commit() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("stream.txt");
        let mut p = Pending::create(&out).unwrap();
        for k in 0..1000 {
            writeln!(p, "line {k}").unwrap();
        }
        assert!(!out.exists());
        p.commit().unwrap();
        let text = std::fs::read_to_string(&out).unwrap();
        assert_eq!(text.lines().count(), 1000);
        assert!(text.ends_with("line 999\n"));
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&out).unwrap().permissions().mode();
            assert_ne!(
                mode & 0o044,
                0,
                "readable by others as the umask allows: {mode:o}"
            );
        }
    }
}
