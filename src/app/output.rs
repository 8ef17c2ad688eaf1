//! Writing output files whole or not at all (LANGUAGE L4.7).

use std::io::Write;
use std::path::Path;

/// Writes `contents` to `path` through a temporary file in the same directory and a rename,
/// so that the file is either the old one or the whole new one, never a part. On error no
/// temporary file is left behind. A path that names a device or a pipe (`/dev/stdout`) is
/// written in place instead, since renaming onto it would replace it.
pub fn write_whole(path: &Path, contents: &[u8]) -> std::io::Result<()> {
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
/// once (so an unwritable path fails before any work), and [`Pending::commit`] writes and
/// renames it. Dropped without a commit, it leaves nothing behind. Committing several
/// pending files after all are written keeps a command's outputs whole together: none is
/// renamed into place unless every one was written.
#[derive(Debug)]
pub struct Pending {
    path: std::path::PathBuf,
    /// The temporary file, or empty when there is nothing to clean up.
    tmp: std::path::PathBuf,
    file: Option<std::fs::File>,
    /// Where the rename goes: the path itself, or the regular file a symlink points to
    /// (so that the link stays a link).
    target: std::path::PathBuf,
    /// Devices and pipes cannot be replaced by a rename: their bytes wait in memory and are
    /// written at the commit, after all the work has succeeded.
    in_place: Option<Vec<u8>>,
}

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
                    tmp: std::path::PathBuf::new(),
                    file: Some(file),
                    target: path.to_path_buf(),
                    in_place: Some(Vec::new()),
                });
            }
        }
        let target = match std::fs::symlink_metadata(path) {
            Ok(m) if m.file_type().is_symlink() => std::fs::canonicalize(path)?,
            _ => path.to_path_buf(),
        };
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let name = target.file_name().ok_or_else(|| {
            std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name")
        })?;
        let tmp = dir.join(format!(
            ".{}.{}.tmp",
            name.to_string_lossy(),
            std::process::id()
        ));
        let file = std::fs::File::create(&tmp)?;
        Ok(Pending {
            path: path.to_path_buf(),
            tmp,
            file: Some(file),
            target,
            in_place: None,
        })
    }

    /// Writes the contents to the temporary file (not yet in place).
    pub fn write(&mut self, contents: &[u8]) -> std::io::Result<()> {
        if let Some(buffer) = &mut self.in_place {
            buffer.extend_from_slice(contents);
            return Ok(());
        }
        let f = self.file.as_mut().expect("written once");
        f.write_all(contents)?;
        f.sync_all()
    }

    /// Moves the written file into place.
    pub fn commit(mut self) -> std::io::Result<()> {
        let file = self.file.take();
        if let Some(buffer) = self.in_place.take() {
            let mut f = file.expect("opened at creation");
            f.write_all(&buffer)?;
            return f.flush();
        }
        let result = std::fs::rename(&self.tmp, &self.target);
        if result.is_ok() {
            // Nothing left to clean up.
            self.tmp = std::path::PathBuf::new();
        }
        result
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        if !self.tmp.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.tmp);
        }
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
