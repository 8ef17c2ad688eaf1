//! `hgsim lsp` end to end (issue 15 item 2): starts the binary, speaks JSON-RPC to it over its
//! standard input and output as an editor does, and checks every answer against what the
//! library (`check_source`, `fmt`, the settings table) says.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{self, Receiver};
use std::time::Duration;

use hgsim::diagnostic::SourceFile;
use hgsim::model::settings::{self, Block};
use serde_json::{json, Value};

struct Client {
    child: Child,
    stdin: ChildStdin,
    messages: Receiver<Value>,
    next_id: i64,
}

impl Client {
    fn start() -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_hgsim"))
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start hgsim lsp");
        let stdin = child.stdin.take().unwrap();
        let mut stdout = BufReader::new(child.stdout.take().unwrap());
        let (tx, messages) = mpsc::channel();
        // A reader thread, so that a server that says nothing fails the test instead of
        // hanging it.
        std::thread::spawn(move || loop {
            let mut length = None;
            loop {
                let mut header = String::new();
                if stdout.read_line(&mut header).unwrap_or(0) == 0 {
                    return;
                }
                let header = header.trim_end();
                if header.is_empty() {
                    break;
                }
                if let Some(n) = header.strip_prefix("Content-Length: ") {
                    length = Some(n.parse::<usize>().unwrap());
                }
            }
            let mut body = vec![0; length.expect("a Content-Length header")];
            stdout.read_exact(&mut body).unwrap();
            if tx.send(serde_json::from_slice(&body).unwrap()).is_err() {
                return;
            }
        });
        Client {
            child,
            stdin,
            messages,
            next_id: 1,
        }
    }

    /// A started server, initialised with these position encodings, with `text` open as `doc`.
    fn opened(doc: &str, text: &str, encodings: &[&str]) -> Client {
        let mut c = Client::start();
        c.request(
            "initialize",
            json!({"capabilities": {"general": {"positionEncodings": encodings}}}),
        );
        c.notify("initialized", json!({}));
        c.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": doc, "languageId": "hgs", "version": 1, "text": text}}),
        );
        c
    }

    fn send(&mut self, message: Value) {
        let body = message.to_string();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).unwrap();
        self.stdin.flush().unwrap();
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    fn next(&self) -> Value {
        self.messages
            .recv_timeout(Duration::from_secs(20))
            .expect("the server answers within 20 s")
    }

    /// Sends a request and returns its response; notifications on the way are dropped.
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        loop {
            let m = self.next();
            if m["id"] == json!(id) {
                return m;
            }
        }
    }

    /// The next `publishDiagnostics` for `uri`.
    fn diagnostics_for(&self, uri: &str) -> Vec<Value> {
        loop {
            let m = self.next();
            if m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri {
                return m["params"]["diagnostics"].as_array().unwrap().clone();
            }
        }
    }
}

fn uri(path: &Path) -> String {
    format!("file://{}", path.display())
}

/// Line and UTF-16 column of a byte offset, computed here independently of the server.
fn utf16_position(text: &str, offset: usize) -> Value {
    let before = &text[..offset];
    let line = before.matches('\n').count();
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    let character: usize = before[start..].chars().map(char::len_utf16).sum();
    json!({"line": line, "character": character})
}

const BROKEN: &str = "scenario \"s\" {\n  map { size 20 x 20 }\n  hunters {\n    count 1\n  }\n  gatherers { count 1 μ -0.5 }\n}\n";
const FIXED: &str = "scenario \"s\" {\n  map { size 20 x 20 }\n  hunters {\n    count 1\n    \n  }\n  gatherers { count 1 μ 0.5 }\n}\n";

#[test]
fn an_editor_session_gets_diagnostics_hover_completion_formatting_and_definitions() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.hgs");
    std::fs::write(&path, BROKEN).unwrap();
    let doc = uri(&path);
    let mut c = Client::start();

    let init = c.request(
        "initialize",
        json!({"processId": null, "rootUri": null, "capabilities": {}}),
    );
    let caps = &init["result"]["capabilities"];
    assert_eq!(caps["positionEncoding"], "utf-16", "{init}");
    assert_eq!(caps["textDocumentSync"], 1, "whole-document sync: {init}");
    assert_eq!(caps["hoverProvider"], true);
    assert_eq!(caps["documentFormattingProvider"], true);
    assert_eq!(caps["definitionProvider"], true);
    assert!(caps["completionProvider"].is_object());
    assert_eq!(init["result"]["serverInfo"]["name"], "hgsim");
    c.notify("initialized", json!({}));

    // didOpen a broken file: the diagnostic `hgsim check` gives, at its span (after `μ`, a
    // character that is two bytes but one UTF-16 unit).
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": doc, "languageId": "hgs", "version": 1, "text": BROKEN}}),
    );
    let diags = c.diagnostics_for(&doc);
    let checked = hgsim::lang::check_file(&path);
    assert_eq!(checked.error_count(), 1, "{:#?}", checked.diagnostics);
    let expected = &checked.diagnostics[0];
    let span = expected.location.as_ref().unwrap().span;
    assert_eq!(diags.len(), 1, "{diags:?}");
    let d = &diags[0];
    assert_eq!(
        d["range"]["start"],
        utf16_position(BROKEN, span.start),
        "{d}"
    );
    assert_eq!(d["range"]["end"], utf16_position(BROKEN, span.end), "{d}");
    assert_eq!(BROKEN[span.start..span.end].trim(), "-0.5");
    assert_eq!(d["severity"], 1);
    assert_eq!(d["code"], expected.code);
    assert_eq!(d["source"], "hgsim");
    let message = d["message"].as_str().unwrap();
    assert!(message.starts_with(&expected.message), "{message}");
    let help = expected.help.as_deref().unwrap();
    assert!(message.ends_with(&format!("help: {help}")), "{message}");

    // didChange to a fixed text: no diagnostics left.
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": doc, "version": 2}, "contentChanges": [{"text": FIXED}]}),
    );
    assert_eq!(c.diagnostics_for(&doc), Vec::<Value>::new());

    // Hover on `μ`: the coordination setting's row of the settings table.
    let mu = FIXED.find('μ').unwrap();
    let hover = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": doc}, "position": utf16_position(FIXED, mu)}),
    );
    let shown = hover["result"]["contents"]["value"].as_str().unwrap();
    let row = settings::lookup(Block::Team, "coordination").unwrap();
    assert_eq!(hover["result"]["contents"]["kind"], "markdown");
    assert!(shown.contains(row.doc), "{shown}");
    assert!(shown.contains(&row.kind.describe()), "{shown}");
    assert!(
        shown.contains(&format!("default: `{}`", row.default)),
        "{shown}"
    );
    let nothing = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": doc}, "position": {"line": 1, "character": 17}}),
    );
    assert_eq!(
        nothing["result"],
        Value::Null,
        "no hover on a number: {nothing}"
    );

    // Completion on the hunters' empty line: the hunters' settings, not the gatherers'.
    let empty_line = FIXED[..FIXED.find("    \n").unwrap()].matches('\n').count();
    let items = c.request(
        "textDocument/completion",
        json!({"textDocument": {"uri": doc}, "position": {"line": empty_line, "character": 4}}),
    );
    let labels: Vec<&str> = items["result"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    for want in ["count", "sensor", "margins", "strategy"] {
        assert!(labels.contains(&want), "{want} in {labels:?}");
    }
    assert!(
        !labels.contains(&"coordination"),
        "hunters take no μ: {labels:?}"
    );

    // Formatting: one edit whose text is `hgsim fmt`'s.
    let edits = c.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": doc}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    let edits = edits["result"].as_array().unwrap();
    assert_eq!(edits.len(), 1);
    let expected = hgsim::lang::fmt::format_source(
        &SourceFile::new(path.display().to_string(), FIXED),
        dir.path(),
    )
    .unwrap();
    assert_eq!(edits[0]["newText"], expected);
    assert_eq!(
        edits[0]["range"]["start"],
        json!({"line": 0, "character": 0})
    );
    assert_eq!(edits[0]["range"]["end"], utf16_position(FIXED, FIXED.len()));

    // Typing `strategy ` in a team block of a file that does not parse yet: the team's
    // strategies, from the table.
    let typing = "scenario \"s\" {\n  hunters {\n    strategy \n  }\n}\n";
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": doc, "version": 3}, "contentChanges": [{"text": typing}]}),
    );
    assert!(!c.diagnostics_for(&doc).is_empty());
    let items = c.request(
        "textDocument/completion",
        json!({"textDocument": {"uri": doc}, "position": {"line": 2, "character": 13}}),
    );
    let labels: Vec<&str> = items["result"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    let hunters: Vec<&str> = settings::STRATEGIES
        .iter()
        .filter(|s| s.teams.contains(&hgsim::model::Role::Hunters))
        .map(|s| s.name)
        .collect();
    assert_eq!(labels, hunters);

    assert_eq!(c.request("shutdown", Value::Null)["result"], Value::Null);
    c.notify("exit", Value::Null);
    let status = wait(&mut c.child);
    assert!(status.success(), "{status:?}");
}

#[test]
fn a_broken_map_file_is_reported_in_the_map_and_on_its_file_statement_and_definition_finds_it() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("m.map");
    std::fs::write(&map, "type octile\nheight 2\nwidth 3\nmap\n...\n..\n").unwrap(); // row 2 short
    let text = "scenario \"s\" {\n  map { file \"m.map\" }\n  tasks { count 2 }\n  hunters { count 1 }\n  gatherers { count 1 }\n}\n";
    let path = dir.path().join("s.hgs");
    std::fs::write(&path, text).unwrap();
    let doc = uri(&path);
    let mut c = Client::opened(&doc, text, &["utf-8", "utf-16"]);
    let checked = hgsim::lang::check_file(&path);
    let expected = &checked.diagnostics[0];
    let in_map = expected.location.as_ref().unwrap();
    assert!(in_map.source.name.ends_with("m.map"), "{expected:#?}");
    // The map's own diagnostics come first, then the document's.
    let map_diags = c.diagnostics_for(&uri(&map));
    assert_eq!(map_diags.len(), 1, "{map_diags:?}");
    assert!(map_diags[0]["message"]
        .as_str()
        .unwrap()
        .starts_with(&expected.message));
    let (line, col) = in_map.source.line_col(in_map.span.start);
    assert_eq!(
        map_diags[0]["range"]["start"],
        json!({"line": line - 1, "character": col - 1})
    );
    let own = c.diagnostics_for(&doc);
    assert_eq!(own.len(), 1, "{own:?}");
    let at = text.find("\"m.map\"").unwrap();
    assert_eq!(
        own[0]["range"]["start"],
        json!({"line": 1, "character": at - text.find("  map").unwrap()})
    );
    assert!(own[0]["message"].as_str().unwrap().contains("m.map"));
    assert_eq!(
        own[0]["relatedInformation"][0]["location"]["uri"],
        uri(&map)
    );

    let def = c.request(
        "textDocument/definition",
        json!({"textDocument": {"uri": doc}, "position": {"line": 1, "character": 15}}),
    );
    assert_eq!(def["result"]["uri"], uri(&map), "{def}");

    // Fixing the map and saving clears both.
    std::fs::write(&map, "type octile\nheight 2\nwidth 3\nmap\n...\n...\n").unwrap();
    c.notify(
        "textDocument/didSave",
        json!({"textDocument": {"uri": doc}}),
    );
    assert_eq!(c.diagnostics_for(&uri(&map)), Vec::<Value>::new());
    assert_eq!(c.diagnostics_for(&doc), Vec::<Value>::new());
    // Formatting a file with errors is refused, not guessed at.
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": doc, "version": 2}, "contentChanges": [{"text": "scenario {"}]}),
    );
    let refused = c.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": doc}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    assert!(
        refused["error"]["message"]
            .as_str()
            .unwrap()
            .starts_with("not formatted"),
        "{refused}"
    );
    drop(c.stdin);
    let status = wait(&mut c.child);
    assert!(
        status.success(),
        "the end of input ends the server: {status:?}"
    );
}

#[test]
fn a_wrong_base_is_reported_in_the_base_and_on_extends_and_hover_and_definition_know_it() {
    // Issue 11.7: `scenario "x" extends "base.hgs"`.
    let dir = tempfile::tempdir().unwrap();
    let base = dir.path().join("base.hgs");
    let base_text = "scenario \"b\" {\n  map { size 9 x 9 }\n  hunters { count 1 speed -1 }\n  gatherers { count 1 }\n}\n";
    std::fs::write(&base, base_text).unwrap();
    let text = "scenario \"s\" extends \"base.hgs\" {\n  runs 2\n}\n";
    let path = dir.path().join("s.hgs");
    std::fs::write(&path, text).unwrap();
    let doc = uri(&path);
    let mut c = Client::opened(&doc, text, &["utf-8"]);
    let in_base = c.diagnostics_for(&uri(&base));
    assert_eq!(in_base.len(), 1, "{in_base:?}");
    let at = base_text.find("-1").unwrap() - base_text.find("  hunters").unwrap();
    assert_eq!(
        in_base[0]["range"]["start"],
        json!({"line": 2, "character": at}),
        "at the base's own line and column"
    );
    let own = c.diagnostics_for(&doc);
    assert_eq!(own.len(), 1, "{own:?}");
    assert_eq!(
        own[0]["range"]["start"],
        json!({"line": 0, "character": text.find("\"base.hgs\"").unwrap()}),
        "shown on the base's path"
    );
    assert!(
        own[0]["message"].as_str().unwrap().contains("base.hgs"),
        "{own:?}"
    );
    let hover = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": doc}, "position": {"line": 0, "character": 15}}),
    );
    let shown = hover["result"]["contents"]["value"].as_str().unwrap();
    assert!(shown.contains("builds on a base file"), "{hover}");
    let def = c.request(
        "textDocument/definition",
        json!({"textDocument": {"uri": doc}, "position": {"line": 0, "character": 25}}),
    );
    assert_eq!(def["result"]["uri"], uri(&base), "{def}");
    drop(c.stdin);
    let status = wait(&mut c.child);
    assert!(status.success(), "{status:?}");
}

#[test]
fn requests_before_initialize_are_refused() {
    let mut c = Client::start();
    let r = c.request("textDocument/hover", json!({}));
    assert_eq!(r["error"]["code"], -32002, "{r}");
    let r = c.request("initialize", json!({"capabilities": {}}));
    assert!(r["result"]["capabilities"].is_object());
    let r = c.request("no/such/method", json!({}));
    assert_eq!(r["error"]["code"], -32601, "{r}");
    c.notify("exit", Value::Null);
    wait(&mut c.child);
}

fn wait(child: &mut Child) -> std::process::ExitStatus {
    for _ in 0..200 {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = child.kill();
    panic!("hgsim lsp did not exit");
}
