//! Writing output files whole or not at all (LANGUAGE L4.7).

use std::io::Write;
use std::path::Path;

/// Writes `contents` to `path` through a temporary file in the same directory and a rename,
/// so that the file is either the old one or the whole new one, never a part. On error no
/// temporary file is left behind.
pub fn write_whole(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"))?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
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
    tmp: std::path::PathBuf,
    file: Option<std::fs::File>,
}

impl Pending {
    /// Reserves `path`.
    pub fn create(path: &Path) -> std::io::Result<Pending> {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let name = path.file_name().ok_or_else(|| {
            std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name")
        })?;
        if path.is_dir() {
            return Err(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "is a directory",
            ));
        }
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
        })
    }

    /// Writes the contents to the temporary file (not yet in place).
    pub fn write(&mut self, contents: &[u8]) -> std::io::Result<()> {
        let f = self.file.as_mut().expect("written once");
        f.write_all(contents)?;
        f.sync_all()
    }

    /// Moves the written file into place.
    pub fn commit(mut self) -> std::io::Result<()> {
        self.file.take();
        let result = std::fs::rename(&self.tmp, &self.path);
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
}
