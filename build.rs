//! Puts the git commit into `hgsim --version` when built from a checkout:
//! `hgsim 0.1.0 (abc1234de)`, or `hgsim 0.1.0` from a source tarball.

use std::path::PathBuf;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    let text = String::from_utf8(out.stdout).ok()?;
    let text = text.trim();
    (out.status.success() && !text.is_empty()).then(|| text.to_string())
}

fn main() {
    let version = env!("CARGO_PKG_VERSION");
    let full = match git(&["rev-parse", "--short=9", "HEAD"]) {
        Some(commit) => format!("{version} ({commit})"),
        None => version.to_string(),
    };
    println!("cargo:rustc-env=HGSIM_VERSION={full}");
    // Rerun on a new commit or checkout only (HEAD, the branch it names, packed refs); a
    // worktree's `.git` is a file, so ask git where its directory is.
    println!("cargo:rerun-if-changed=build.rs");
    if let Some(dir) = git(&["rev-parse", "--git-dir"]).map(PathBuf::from) {
        let head = dir.join("HEAD");
        println!("cargo:rerun-if-changed={}", head.display());
        if let Ok(text) = std::fs::read_to_string(&head) {
            if let Some(r) = text.strip_prefix("ref: ") {
                let common =
                    git(&["rev-parse", "--git-common-dir"]).map_or(dir.clone(), PathBuf::from);
                println!("cargo:rerun-if-changed={}", common.join(r.trim()).display());
                println!(
                    "cargo:rerun-if-changed={}",
                    common.join("packed-refs").display()
                );
            }
        }
    }
}
