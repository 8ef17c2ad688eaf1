//! Lowering of `scenario "name" extends "base.hgs"` (docs/language.md, "Sharing a base"):
//! finds, reads and lowers the base file (and its own bases) into the scenario that the
//! extending file then lowers onto, so that its settings override and its blocks merge.
//!
//! Each base is lowered from its own source, so that its diagnostics and the origins of its
//! settings point into it (its name, line and column), with a note naming the `extends` that
//! loaded it. Chains are bounded by [`MAX_EXTENDS_DEPTH`] and cut at the first file met again.

use std::path::{Path, PathBuf};

use super::{display_path, read_limited, Lowerer, ReadError};
use crate::diagnostic::{Diagnostic, Location, SourceFile, Span};
use crate::lang::ast::{BlockName, Extends};
use crate::lang::{parser, MAX_SOURCE_BYTES};
use crate::model::MapOp;

/// Most files in one chain of `extends`, the extending file included: deep enough for any
/// layering a study needs (paper → map → figure), small enough that a hostile chain of
/// generated files costs at most this many 1 MiB reads.
pub const MAX_EXTENDS_DEPTH: usize = 16;

impl Lowerer<'_> {
    /// Loads the base named by `extends` and makes its lowered scenario the starting point of
    /// this one. On any problem the scenario starts blank and the cross-setting checks are
    /// skipped (they would only report what the missing base would have given).
    pub(super) fn extend(&mut self, ext: &Extends) {
        match self.load_base(ext) {
            Ok(()) => {}
            Err(d) => {
                self.error(d);
                self.base_failed = true;
                self.structure_ok = false;
            }
        }
    }

    fn load_base(&mut self, ext: &Extends) -> Result<(), Diagnostic> {
        let (raw, at) = match &ext.path {
            Some(BlockName::Str(p)) => (p.node.clone(), p.span),
            other => {
                let at = match other {
                    Some(BlockName::Bad(span)) => *span,
                    _ => ext.keyword,
                };
                return Err(Diagnostic::error(
                    "hgs::extends",
                    "`extends` needs the base file's path in double quotes",
                )
                .at(self.loc(at), "expected a path such as \"../simple.hgs\"")
                .with_help(
                    "write e.g. `scenario \"fig5\" extends \"../simple.hgs\" {`; the path is relative to this file's directory",
                ));
            }
        };
        let here = self.loc(at);
        self.extends_at = Some(here.clone());
        let relative = Path::new(&raw);
        if relative.extension().is_none_or(|e| e != "hgs") {
            return Err(Diagnostic::error(
                "hgs::extends",
                format!("`{raw}` is not a `.hgs` scenario file"),
            )
            .at(here, "a scenario extends another scenario file")
            .with_help(
                "name a `.hgs` file; a MovingAI map goes in the map block as `file \"….map\"`",
            ));
        }
        let path = self.base_dir.join(relative);
        let mut shown = display_path(&path);
        let canonical = std::fs::canonicalize(&path).map_err(|e| {
            Diagnostic::error(
                "hgs::extends",
                format!("cannot read the base `{shown}`: {e}"),
            )
            .at(here.clone(), "no such base")
            .with_help(format!(
                "the path is relative to the directory of `{}`",
                self.source.name
            ))
        })?;
        // `figures/../simple.hgs` is shown as `simple.hgs` when that names the same file
        // (it may not, through a symbolic link).
        let tidy = lexically_normal(&path);
        let path = if std::fs::canonicalize(&tidy).is_ok_and(|t| t == canonical) {
            shown = display_path(&tidy);
            tidy
        } else {
            path
        };
        if let Some(k) = self.chain.iter().position(|c| *c == canonical) {
            let (message, help) = if k + 1 == self.chain.len() {
                (
                    format!("`{}` extends itself", self.source.name),
                    "remove `extends`, or name another file".to_string(),
                )
            } else {
                let names: Vec<String> = self.chain[k..]
                    .iter()
                    .chain(std::iter::once(&canonical))
                    .map(|p| format!("`{}`", p.file_name().unwrap_or_default().to_string_lossy()))
                    .collect();
                (
                    format!("a cycle of bases: {}", names.join(" extends ")),
                    "a base cannot extend a file that extends it; remove one of the `extends`"
                        .to_string(),
                )
            };
            return Err(Diagnostic::error("hgs::extends", message)
                .at(here, "extended again here")
                .with_help(help));
        }
        if self.chain.len() >= MAX_EXTENDS_DEPTH {
            return Err(Diagnostic::error(
                "hgs::extends",
                format!("more than {MAX_EXTENDS_DEPTH} files in a chain of `extends`"),
            )
            .at(here, "one base too many")
            .with_help("merge some of the bases; a chain this long is hard to read anyway"));
        }
        let source = read_base(&path, &shown).map_err(|d| match d.location {
            Some(_) => d.with_related(here.clone(), "extended here"),
            None => d.located(here.clone()),
        })?;
        let (file, syntax) = parser::parse_file(&source);
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut chain = self.chain.clone();
        chain.push(canonical);
        let base_ok = syntax.is_empty();
        let mut base = Lowerer::new(&source, &dir, base_ok, &file, chain);
        base.is_base = true;
        base.diags = syntax;
        let present = base.file(&file);
        let failed = !present
            || !base_ok
            || !base.structure_ok
            || base.base_failed
            || base.diags.iter().any(Diagnostic::is_error);
        for d in base.diags {
            self.error(d.with_related(here.clone(), "extended here"));
        }
        if failed {
            // Its problems are reported; what follows would only repeat them.
            self.base_failed = true;
            self.structure_ok = false;
        }
        self.s = base.s;
        // Map files are named relative to the base; the scenario speaks for this file.
        if let Some(dir) = relative.parent().filter(|d| !d.as_os_str().is_empty()) {
            for op in &mut self.s.map.ops {
                if let MapOp::File { path, .. } = op {
                    *path = dir.join(&*path);
                }
            }
        }
        self.map_seen = base.map_seen;
        self.map_broken |= base.map_broken;
        self.experiment_broken |= base.experiment_broken;
        Ok(())
    }
}

/// `path` with each `dir/..` pair removed, without asking the file system.
fn lexically_normal(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out: Vec<Component> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    if out.is_empty() {
        return PathBuf::from(".");
    }
    out.iter().collect()
}

/// Reads a base file as UTF-8 within [`MAX_SOURCE_BYTES`]; the error has no location unless
/// it is inside the base (a byte that is not UTF-8).
fn read_base(path: &Path, shown: &str) -> Result<std::sync::Arc<SourceFile>, Diagnostic> {
    let bytes = read_limited(path, MAX_SOURCE_BYTES as u64).map_err(|e| match e {
        ReadError::Io(e) => Diagnostic::error(
            "hgs::extends",
            format!("cannot read the base `{shown}`: {e}"),
        )
        .with_label("cannot read this base")
        .with_help("check the path and the file's permissions"),
        ReadError::TooLarge => Diagnostic::error(
            "hgs::extends",
            format!(
                "the base `{shown}` is larger than the {} MiB a scenario file may have",
                MAX_SOURCE_BYTES >> 20
            ),
        )
        .with_label("too large")
        .with_help("a base is a scenario file; put large maps in a MovingAI `file \"….map\"`"),
    })?;
    String::from_utf8(bytes)
        .map(|text| SourceFile::new(shown, text))
        .map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let lossy = SourceFile::new(shown, String::from_utf8_lossy(e.as_bytes()).into_owned());
            Diagnostic::error(
                "hgs::extends",
                format!("the base `{shown}` is not UTF-8 text"),
            )
            .at(
                Location::new(&lossy, Span::new(at, at + 1)),
                "this byte is not UTF-8",
            )
            .with_help("`.hgs` files are UTF-8 (docs/language.md, “Lexical rules”)")
        })
}
