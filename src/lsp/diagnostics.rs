//! `hgsim check`'s diagnostics as the protocol's: the same message, help and spans. A problem
//! inside a map file that the document loads with `file "…"` is published for the map file
//! and also shown on the document's `file` statement, so that it is seen where it was caused.

use std::path::Path;

use lsp_types::{
    DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, Range, Uri,
};

use super::text::{self, Encoding};
use super::Doc;
use crate::diagnostic::{Diagnostic, Severity, SourceFile, Span};
use crate::lang::ast::{BlockName, MapStmt, ScenarioStmt, TopItem};

/// The document's diagnostics (`None`) and those of other files, by file.
pub fn convert(
    diagnostics: &[Diagnostic],
    doc: &Doc,
    enc: Encoding,
) -> Vec<(Option<Uri>, Vec<lsp_types::Diagnostic>)> {
    let own_name = &doc.text.name;
    let map_files = map_file_statements(doc);
    let extends = extends_span(doc);
    let mut own = Vec::new();
    let mut others: Vec<(Uri, Vec<lsp_types::Diagnostic>)> = Vec::new();
    for d in diagnostics {
        let related = related(d, doc, enc);
        let Some(loc) = d.location.as_ref().filter(|l| &l.source.name != own_name) else {
            let range = d
                .location
                .as_ref()
                .map_or_else(Range::default, |l| text::range(&l.source.text, l.span, enc));
            own.push(lsp(d, range, d.message.clone(), related));
            continue;
        };
        // A diagnostic in another file: a map file this document loads.
        let range = text::range(&loc.source.text, loc.span, enc);
        let uri = text::path_to_uri(Path::new(&loc.source.name));
        if let Some(uri) = &uri {
            let list = match others.iter_mut().find(|(u, _)| u == uri) {
                Some((_, list)) => list,
                None => {
                    others.push((uri.clone(), Vec::new()));
                    &mut others.last_mut().expect("just pushed").1
                }
            };
            list.push(lsp(d, range, d.message.clone(), related.clone()));
        }
        // On the statement that loads that file; a base's own base is shown on `extends`.
        let at = map_files
            .iter()
            .find(|(name, _)| name == &loc.source.name)
            .map(|(_, span)| *span)
            .or(extends)
            .map_or_else(Range::default, |span| {
                text::range(&doc.text.text, span, enc)
            });
        let mut related = related;
        if let Some(uri) = uri {
            related.insert(
                0,
                DiagnosticRelatedInformation {
                    location: Location::new(uri, range),
                    message: d.label.clone(),
                },
            );
        }
        let message = format!("in `{}`: {}", loc.source.name, d.message);
        own.push(lsp(d, at, message, related));
    }
    let mut out = vec![(None, own)];
    out.extend(others.into_iter().map(|(u, l)| (Some(u), l)));
    out
}

fn lsp(
    d: &Diagnostic,
    range: Range,
    message: String,
    related: Vec<DiagnosticRelatedInformation>,
) -> lsp_types::Diagnostic {
    let mut text = message;
    if !d.label.is_empty() {
        text.push('\n');
        text.push_str(&d.label);
    }
    if let Some(help) = &d.help {
        text.push_str("\nhelp: ");
        text.push_str(help);
    }
    lsp_types::Diagnostic {
        range,
        severity: Some(match d.severity {
            Severity::Error => DiagnosticSeverity::ERROR,
            Severity::Warning => DiagnosticSeverity::WARNING,
        }),
        code: Some(NumberOrString::String(d.code.to_string())),
        source: Some("hgsim".to_string()),
        message: text,
        related_information: (!related.is_empty()).then_some(related),
        ..lsp_types::Diagnostic::default()
    }
}

/// A diagnostic's secondary spans ("first set here"), where they can be named by a URI.
fn related(d: &Diagnostic, doc: &Doc, enc: Encoding) -> Vec<DiagnosticRelatedInformation> {
    d.related
        .iter()
        .filter_map(|(loc, label)| {
            let uri = uri_of(&loc.source, doc)?;
            Some(DiagnosticRelatedInformation {
                location: Location::new(uri, text::range(&loc.source.text, loc.span, enc)),
                message: label.clone(),
            })
        })
        .collect()
}

fn uri_of(source: &SourceFile, doc: &Doc) -> Option<Uri> {
    if source.name == doc.text.name {
        return match &doc.path {
            Some(p) => text::path_to_uri(p),
            None => source.name.parse().ok(),
        };
    }
    text::path_to_uri(Path::new(&source.name))
}

/// A path joined to the document's directory as lowering names its source.
fn shown_path(base: &Path, path: &str) -> String {
    let shown = base.join(path).to_string_lossy().replace('\\', "/");
    let mut shown = shown.as_str();
    while let Some(rest) = shown.strip_prefix("./") {
        shown = rest;
    }
    shown.to_string()
}

/// The span of the document's `extends "…"`, where problems of its bases' bases are shown.
fn extends_span(doc: &Doc) -> Option<Span> {
    let (file, _) = crate::lang::parse(&doc.text);
    file.items.iter().find_map(|item| match item {
        TopItem::Scenario(s) => s.extends.as_ref().map(|e| e.span),
        _ => None,
    })
}

/// Each `file "…"` statement (and the `extends "…"`) of the document: the name its map's diagnostics carry (the path
/// joined to the document's directory, as lowering shows it) and the span of its path.
fn map_file_statements(doc: &Doc) -> Vec<(String, Span)> {
    let (file, _) = crate::lang::parse(&doc.text);
    let base = doc.base_dir();
    let mut out = Vec::new();
    for item in &file.items {
        let TopItem::Scenario(s) = item else { continue };
        if let Some(BlockName::Str(path)) = s.extends.as_ref().and_then(|e| e.path.as_ref()) {
            out.push((shown_path(&base, &path.node), path.span));
        }
        for stmt in &s.stmts {
            let ScenarioStmt::Map(m) = stmt else { continue };
            for stmt in &m.stmts {
                if let MapStmt::File { path, .. } = stmt {
                    out.push((shown_path(&base, &path.node), path.span));
                }
            }
        }
    }
    out
}
