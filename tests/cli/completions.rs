//! `hgsim completions SHELL` and `hgsim man` (issue 15 item 5): generated from the binary's
//! clap definition, so they name every subcommand and flag the binary has.

use crate::harness::command as hgsim;

fn stdout(args: &[&str]) -> String {
    let out = hgsim().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {out:?}");
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn completion_scripts_name_every_subcommand_and_bash_reads_its_script() {
    let bash = stdout(&["completions", "bash"]);
    for word in [
        "_hgsim()",
        "check",
        "run",
        "experiment",
        "fmt",
        "lsp",
        "--explain",
        "--jobs",
    ] {
        assert!(bash.contains(word), "bash script lacks {word}");
    }
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("hgsim.bash");
    std::fs::write(&script, &bash).unwrap();
    // In a real bash, the script completes `hgsim fm` to `hgsim fmt`.
    let out = std::process::Command::new("bash")
        .arg("-c")
        .arg(format!(
            "source {} && COMP_WORDS=(hgsim fm) COMP_CWORD=1 COMP_LINE='hgsim fm' COMP_POINT=8 \
             && _hgsim hgsim fm hgsim && printf '%s\\n' \"${{COMPREPLY[@]}}\"",
            script.display()
        ))
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        "fmt",
        "{out:?}"
    );
    for shell in ["zsh", "fish", "elvish", "powershell"] {
        let script = stdout(&["completions", shell]);
        assert!(
            script.contains("hgsim") && script.contains("fmt"),
            "{shell}"
        );
    }
    let zsh = stdout(&["completions", "zsh"]);
    assert!(zsh.starts_with("#compdef hgsim"), "{zsh}");
}

#[test]
fn an_unknown_shell_is_a_usage_error() {
    let out = hgsim().args(["completions", "tcsh"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("possible values"));
}

#[test]
fn the_man_page_is_roff_with_every_subcommand() {
    let man = stdout(&["man"]);
    assert!(
        man.starts_with(".ie \\n(.g .ds Aq") || man.contains(".TH hgsim 1"),
        "{man}"
    );
    assert!(man.contains(".TH hgsim 1"), "{man}");
    assert!(
        man.contains("Simulate hunter\\-and\\-gatherer multirobot missions"),
        "{man}"
    );
    for sub in [
        "check",
        "run",
        "trace",
        "experiment",
        "fmt",
        "lsp",
        "completions",
        "man",
    ] {
        assert!(
            man.contains(&format!("hgsim\\-{sub}")),
            "{sub} missing from the man page"
        );
    }
}
