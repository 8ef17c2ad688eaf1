//! The `.hgs` language server (`hgsim lsp`, issue 15 item 2): JSON-RPC over a byte stream
//! (`lsp-server` frames the messages, `lsp-types` types them), one thread, one request at a
//! time — checking a scenario takes milliseconds, so nothing needs to run in the background.
//!
//! What it offers: diagnostics on open, change and save, the very ones `hgsim check` prints
//! (`check_source` on the editor's text; problems inside a map file referenced by `file "…"`
//! are published for that file and shown on the `file` statement too); hover on a setting or
//! strategy (its documentation, kind, range and default, from the settings table); completion
//! of block names, the settings of the block at hand, strategy names and their settings,
//! parameter paths and values; whole-document formatting through [`crate::lang::fmt`]; and go
//! to definition on a `file "…"` path. Documents are synchronised whole.

mod context;
mod diagnostics;
mod docs;
mod text;

use std::collections::HashMap;
use std::io::{self, BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use lsp_server::{ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types::{
    notification::{self as note, Notification as _},
    request::{self as req, Request as _},
    CompletionOptions, CompletionParams, CompletionResponse, DocumentFormattingParams,
    GotoDefinitionParams, GotoDefinitionResponse, Hover, HoverContents, HoverParams,
    HoverProviderCapability, InitializeParams, InitializeResult, Location, MarkupContent,
    MarkupKind, OneOf, PositionEncodingKind, PublishDiagnosticsParams, ServerCapabilities,
    ServerInfo, TextDocumentPositionParams, TextDocumentSyncCapability, TextDocumentSyncKind,
    TextEdit, Uri,
};

use crate::diagnostic::SourceFile;
use crate::lang::ast;
use text::Encoding;

/// Serves one session over `input` and `output` until `exit`, or the end of `input`.
pub(crate) fn serve(mut input: &mut dyn BufRead, mut output: &mut dyn Write) -> io::Result<()> {
    let mut server = Server::default();
    while let Some(message) = Message::read(&mut input)? {
        match message {
            Message::Request(request) => {
                let response = server.request(request);
                Message::Response(response).write(&mut output)?;
            }
            Message::Notification(n) if n.method == note::Exit::METHOD => break,
            Message::Notification(n) => server.notification(n),
            // This server sends no requests, so it expects no responses.
            Message::Response(_) => {}
        }
        for n in server.outbox.drain(..) {
            Message::Notification(n).write(&mut output)?;
        }
        output.flush()?;
    }
    Ok(())
}

/// An open document.
struct Doc {
    text: Arc<SourceFile>,
    /// Where its `file "…"` paths start; `None` for a document that is not a file on disk
    /// (then the current directory).
    path: Option<PathBuf>,
}

impl Doc {
    fn base_dir(&self) -> PathBuf {
        match self.path.as_deref().and_then(Path::parent) {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => std::env::current_dir().unwrap_or_else(|_| PathBuf::from(".")),
        }
    }
}

#[derive(Default)]
struct Server {
    initialized: bool,
    shut_down: bool,
    encoding: Option<Encoding>,
    docs: HashMap<Uri, Doc>,
    /// The other files (maps) each document's last check published diagnostics for.
    published: HashMap<Uri, Vec<Uri>>,
    outbox: Vec<Notification>,
}

fn error(id: RequestId, code: ErrorCode, message: impl Into<String>) -> Response {
    Response::new_err(id, code as i32, message.into())
}

impl Server {
    fn enc(&self) -> Encoding {
        self.encoding.unwrap_or(Encoding::Utf16)
    }

    fn request(&mut self, r: Request) -> Response {
        if r.method == req::Initialize::METHOD {
            return self.initialize(r);
        }
        if !self.initialized {
            return error(r.id, ErrorCode::ServerNotInitialized, "initialize first");
        }
        if self.shut_down {
            return error(r.id, ErrorCode::InvalidRequest, "the server is shut down");
        }
        let id = r.id.clone();
        let result = match r.method.as_str() {
            req::Shutdown::METHOD => {
                self.shut_down = true;
                Ok(serde_json::Value::Null)
            }
            req::Formatting::METHOD => params(r).and_then(|p| self.format(p)),
            req::GotoDefinition::METHOD => params(r).map(|p| to_json(self.definition(p))),
            req::HoverRequest::METHOD => params(r).map(|p| to_json(self.hover(p))),
            req::Completion::METHOD => params(r).map(|p| to_json(self.completion(p))),
            _ => Err((
                ErrorCode::MethodNotFound,
                format!("no method `{}`", r.method),
            )),
        };
        match result {
            Ok(value) => Response::new_ok(id, value),
            Err((code, message)) => error(id, code, message),
        }
    }

    fn initialize(&mut self, r: Request) -> Response {
        let params: InitializeParams = match serde_json::from_value(r.params) {
            Ok(p) => p,
            Err(e) => return error(r.id, ErrorCode::InvalidParams, e.to_string()),
        };
        let offered = params
            .capabilities
            .general
            .and_then(|g| g.position_encodings)
            .unwrap_or_default();
        let encoding = if offered.contains(&PositionEncodingKind::UTF8) {
            Encoding::Utf8
        } else {
            Encoding::Utf16
        };
        self.encoding = Some(encoding);
        self.initialized = true;
        let capabilities = ServerCapabilities {
            position_encoding: Some(match encoding {
                Encoding::Utf8 => PositionEncodingKind::UTF8,
                Encoding::Utf16 => PositionEncodingKind::UTF16,
            }),
            text_document_sync: Some(TextDocumentSyncCapability::Kind(TextDocumentSyncKind::FULL)),
            document_formatting_provider: Some(OneOf::Left(true)),
            definition_provider: Some(OneOf::Left(true)),
            hover_provider: Some(HoverProviderCapability::Simple(true)),
            completion_provider: Some(CompletionOptions {
                trigger_characters: Some(vec![" ".to_string(), ".".to_string()]),
                ..CompletionOptions::default()
            }),
            ..ServerCapabilities::default()
        };
        let result = InitializeResult {
            capabilities,
            server_info: Some(ServerInfo {
                name: "hgsim".to_string(),
                version: Some(env!("CARGO_PKG_VERSION").to_string()),
            }),
        };
        Response::new_ok(r.id, result)
    }

    fn notification(&mut self, n: Notification) {
        if !self.initialized {
            return; // the protocol drops notifications before `initialize`
        }
        let method = n.method.clone();
        match method.as_str() {
            note::DidOpenTextDocument::METHOD => {
                if let Some(p) = extract::<lsp_types::DidOpenTextDocumentParams>(n) {
                    self.open(p.text_document.uri, p.text_document.text);
                }
            }
            note::DidChangeTextDocument::METHOD => {
                if let Some(p) = extract::<lsp_types::DidChangeTextDocumentParams>(n) {
                    // Whole-document sync: the last change is the whole text.
                    if let Some(change) = p.content_changes.into_iter().last() {
                        self.open(p.text_document.uri, change.text);
                    }
                }
            }
            note::DidSaveTextDocument::METHOD => {
                // A map file may have changed on disk: check again.
                if let Some(p) = extract::<lsp_types::DidSaveTextDocumentParams>(n) {
                    self.publish(&p.text_document.uri);
                }
            }
            note::DidCloseTextDocument::METHOD => {
                if let Some(p) = extract::<lsp_types::DidCloseTextDocumentParams>(n) {
                    let uri = p.text_document.uri;
                    self.docs.remove(&uri);
                    let mut cleared = self.published.remove(&uri).unwrap_or_default();
                    cleared.push(uri);
                    for uri in cleared {
                        self.send_diagnostics(uri, Vec::new());
                    }
                }
            }
            _ => {}
        }
    }

    fn open(&mut self, uri: Uri, text: String) {
        let path = text::uri_to_path(&uri);
        let name = match &path {
            Some(p) => p.display().to_string(),
            None => uri.as_str().to_string(),
        };
        self.docs.insert(
            uri.clone(),
            Doc {
                text: SourceFile::new(name, text),
                path,
            },
        );
        self.publish(&uri);
    }

    /// Checks a document and publishes its diagnostics, and those of the map files it uses;
    /// files that had diagnostics from it before and have none now are cleared.
    fn publish(&mut self, uri: &Uri) {
        let Some(doc) = self.docs.get(uri) else {
            return;
        };
        let checked = crate::lang::check_source(Arc::clone(&doc.text), &doc.base_dir());
        let by_file = diagnostics::convert(&checked.diagnostics, doc, self.enc());
        let before = self.published.remove(uri).unwrap_or_default();
        let mut now = Vec::new();
        let mut own = Vec::new();
        for (target, list) in by_file {
            match target {
                None => own = list,
                Some(other) => {
                    now.push(other.clone());
                    self.send_diagnostics(other, list);
                }
            }
        }
        for stale in before.into_iter().filter(|u| !now.contains(u)) {
            self.send_diagnostics(stale, Vec::new());
        }
        self.published.insert(uri.clone(), now);
        self.send_diagnostics(uri.clone(), own);
    }

    fn send_diagnostics(&mut self, uri: Uri, diagnostics: Vec<lsp_types::Diagnostic>) {
        self.outbox.push(Notification::new(
            note::PublishDiagnostics::METHOD.to_string(),
            PublishDiagnosticsParams {
                uri,
                diagnostics,
                version: None,
            },
        ));
    }

    fn doc(&self, uri: &Uri) -> Result<&Doc, (ErrorCode, String)> {
        self.docs.get(uri).ok_or_else(|| {
            (
                ErrorCode::InvalidParams,
                format!("`{}` is not open", uri.as_str()),
            )
        })
    }

    fn format(
        &self,
        p: DocumentFormattingParams,
    ) -> Result<serde_json::Value, (ErrorCode, String)> {
        let doc = self.doc(&p.text_document.uri)?;
        let text = &doc.text.text;
        match crate::lang::fmt::format_source(&doc.text, &doc.base_dir()) {
            Ok(formatted) if formatted == **text => Ok(to_json(Vec::<TextEdit>::new())),
            Ok(formatted) => Ok(to_json(vec![TextEdit {
                range: text::range(
                    text,
                    crate::diagnostic::Span::new(0, text.len()),
                    self.enc(),
                ),
                new_text: formatted,
            }])),
            Err(diagnostics) => {
                let errors = diagnostics.iter().filter(|d| d.is_error()).count();
                Err((
                    ErrorCode::RequestFailed,
                    format!(
                        "not formatted: the file has {errors} error{} (see its problems)",
                        if errors == 1 { "" } else { "s" }
                    ),
                ))
            }
        }
    }

    /// The document and the byte offset of a position in it, with its syntax tree.
    fn at(&self, at: &TextDocumentPositionParams) -> Option<(&Doc, usize, ast::File)> {
        let doc = self.docs.get(&at.text_document.uri)?;
        let offset = text::offset(&doc.text.text, at.position, self.enc());
        let (file, _) = crate::lang::parse(&doc.text);
        Some((doc, offset, file))
    }

    fn hover(&self, p: HoverParams) -> Option<Hover> {
        let (_, offset, file) = self.at(&p.text_document_position_params)?;
        let value = docs::hover(&context::word(&file, offset)?)?;
        Some(Hover {
            contents: HoverContents::Markup(MarkupContent {
                kind: MarkupKind::Markdown,
                value,
            }),
            range: None,
        })
    }

    fn completion(&self, p: CompletionParams) -> Option<CompletionResponse> {
        let (doc, offset, file) = self.at(&p.text_document_position)?;
        let text = &doc.text.text;
        let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
        let line = &text[line_start..offset];
        // A comment has no completions.
        if line.contains('#') {
            return None;
        }
        let items = docs::completions(&context::place(&file, offset), line);
        Some(CompletionResponse::Array(items))
    }

    fn definition(&self, p: GotoDefinitionParams) -> Option<GotoDefinitionResponse> {
        let (doc, offset, file) = self.at(&p.text_document_position_params)?;
        let path = match context::word(&file, offset)? {
            context::Word::MapFile(path) | context::Word::BaseFile(path) => path,
            _ => return None,
        };
        let full = doc.base_dir().join(path);
        let uri = text::path_to_uri(&std::path::absolute(&full).ok()?)?;
        Some(GotoDefinitionResponse::Scalar(Location::new(
            uri,
            lsp_types::Range::default(),
        )))
    }
}

fn params<P: serde::de::DeserializeOwned>(r: Request) -> Result<P, (ErrorCode, String)> {
    serde_json::from_value(r.params).map_err(|e| (ErrorCode::InvalidParams, e.to_string()))
}

/// A notification's parameters; a malformed notification is dropped (it has no reply).
fn extract<P: serde::de::DeserializeOwned>(n: Notification) -> Option<P> {
    serde_json::from_value(n.params).ok()
}

fn to_json(value: impl serde::Serialize) -> serde_json::Value {
    serde_json::to_value(value).expect("protocol types serialise")
}
