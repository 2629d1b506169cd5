//! `htnc lsp`: a Language Server Protocol server for `.htn` files, synchronous, over any
//! `lsp_server::Connection` (stdio for editors, an in-memory pair for tests).
//!
//! Every open document and the workspace's other `.htn` files are kept parsed and indexed; a
//! change re-checks the file's group (a domain with the problem files that use it) and
//! publishes the group's diagnostics. Requests are answered from the last analysis.

mod complete;
mod edit;
pub mod index;
mod navigate;
pub mod position;
mod tokens;
pub mod workspace;

use std::path::PathBuf;

use lsp_server::{Connection, ExtractError, Message, Notification, Request, Response};
use lsp_types::notification::{self as note, Notification as _};
use lsp_types::request::{self as req, Request as _};
use lsp_types::{PublishDiagnosticsParams, Uri};
use serde_json::json;

use crate::hooks::Hooks;
use workspace::Workspace;

/// Why the server stopped other than by `shutdown` and `exit`.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// The client broke the protocol (or the connection dropped).
    #[error("language server protocol: {0}")]
    Protocol(#[from] lsp_server::ProtocolError),
    /// The client's `initialize` parameters could not be read.
    #[error("initialize: {0}")]
    Initialize(#[from] serde_json::Error),
    /// The connection closed while the server was sending.
    #[error("the client went away")]
    Disconnected,
}

/// A request's failure, sent back as the response's error.
pub(crate) struct Failure {
    code: i32,
    message: String,
}

impl Failure {
    /// The request was valid but cannot be carried out (a refused rename, an unformattable file).
    pub(crate) fn refused(message: impl Into<String>) -> Failure {
        Failure { code: lsp_server::ErrorCode::RequestFailed as i32, message: message.into() }
    }
}

/// Serves one client until it sends `exit` (after `shutdown`) or the connection closes.
pub fn serve(connection: &Connection, hooks: Hooks) -> Result<(), ServeError> {
    let (id, params) = connection.initialize_start()?;
    let init: lsp_types::InitializeParams = serde_json::from_value(params)?;
    connection.initialize_finish(
        id,
        json!({
            "capabilities": capabilities(),
            "serverInfo": { "name": "htnc", "version": env!("CARGO_PKG_VERSION") },
        }),
    )?;
    let mut server = Server { ws: Workspace::new(&roots(&init), hooks), connection };
    server.publish_all()?;
    for message in &connection.receiver {
        match message {
            Message::Request(request) => {
                if connection.handle_shutdown(&request)? {
                    return Ok(());
                }
                // A request only reads the analysis: a bug in one answer must not take the
                // editor's server down with it.
                let id = request.id.clone();
                let response = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| server.request(request)))
                    .unwrap_or_else(|_| {
                        let message = "htnc lsp: internal error answering this request (a bug: please report it)";
                        Response::new_err(id, lsp_server::ErrorCode::InternalError as i32, message.to_string())
                    });
                server.send(Message::Response(response))?;
            }
            Message::Notification(n) => server.notification(n)?,
            Message::Response(_) => {}
        }
    }
    Ok(())
}

/// What the server offers: standard methods only, so any client works.
fn capabilities() -> serde_json::Value {
    json!({
        "positionEncoding": "utf-16",
        "textDocumentSync": { "openClose": true, "change": 2, "save": { "includeText": false } },
        "hoverProvider": true,
        "definitionProvider": true,
        "referencesProvider": true,
        "renameProvider": { "prepareProvider": true },
        "documentSymbolProvider": true,
        "completionProvider": { "triggerCharacters": ["(", "?", "!"] },
        "semanticTokensProvider": { "legend": tokens::legend(), "full": true },
        "codeActionProvider": { "codeActionKinds": ["quickfix"] },
        "documentFormattingProvider": true,
    })
}

/// The folders to index: the workspace folders, else the root.
fn roots(init: &lsp_types::InitializeParams) -> Vec<PathBuf> {
    let folders = init.workspace_folders.iter().flatten().filter_map(|f| workspace::uri_path(&f.uri));
    let mut roots: Vec<PathBuf> = folders.collect();
    #[allow(deprecated)]
    if roots.is_empty()
        && let Some(root) = init.root_uri.as_ref().and_then(workspace::uri_path)
    {
        roots.push(root);
    }
    roots
}

struct Server<'c> {
    ws: Workspace,
    connection: &'c Connection,
}

impl Server<'_> {
    fn send(&self, message: Message) -> Result<(), ServeError> {
        self.connection.sender.send(message).map_err(|_| ServeError::Disconnected)
    }

    fn publish(&self, uris: &[Uri]) -> Result<(), ServeError> {
        for uri in uris {
            let (diagnostics, version) = match self.ws.file(uri) {
                Some(f) => (f.diagnostics.clone(), f.version),
                None => (Vec::new(), None),
            };
            let params = PublishDiagnosticsParams { uri: uri.clone(), diagnostics, version };
            self.send(Message::Notification(Notification::new(note::PublishDiagnostics::METHOD.to_string(), params)))?;
        }
        Ok(())
    }

    /// Publishes every file's diagnostics once, after the workspace is first checked.
    fn publish_all(&self) -> Result<(), ServeError> {
        let uris: Vec<Uri> = self.ws.files().filter(|f| !f.diagnostics.is_empty()).map(|f| f.uri.clone()).collect();
        self.publish(&uris)
    }

    fn notification(&mut self, n: Notification) -> Result<(), ServeError> {
        let changed = match n.method.as_str() {
            note::DidOpenTextDocument::METHOD => match params::<note::DidOpenTextDocument>(n) {
                Some(p) => self.ws.set(p.text_document.uri, p.text_document.text, Some(p.text_document.version)),
                None => Vec::new(),
            },
            note::DidChangeTextDocument::METHOD => match params::<note::DidChangeTextDocument>(n) {
                Some(p) => self.ws.change(p.text_document.uri, p.text_document.version, &p.content_changes),
                None => Vec::new(),
            },
            note::DidCloseTextDocument::METHOD => match params::<note::DidCloseTextDocument>(n) {
                Some(p) => self.ws.close(&p.text_document.uri),
                None => Vec::new(),
            },
            note::DidChangeWatchedFiles::METHOD => match params::<note::DidChangeWatchedFiles>(n) {
                Some(p) => p.changes.into_iter().flat_map(|c| self.ws.on_disk(c.uri)).collect(),
                None => Vec::new(),
            },
            _ => Vec::new(),
        };
        self.publish(&changed)
    }

    fn request(&mut self, r: Request) -> Response {
        let id = r.id.clone();
        let ws = &self.ws;
        let result = match r.method.as_str() {
            req::HoverRequest::METHOD => answer::<req::HoverRequest>(r, |p| Ok(navigate::hover(ws, &p))),
            req::GotoDefinition::METHOD => answer::<req::GotoDefinition>(r, |p| Ok(navigate::definition(ws, &p))),
            req::References::METHOD => answer::<req::References>(r, |p| Ok(navigate::references(ws, &p))),
            req::PrepareRenameRequest::METHOD => {
                answer::<req::PrepareRenameRequest>(r, |p| edit::prepare_rename(ws, &p).map(Some))
            }
            req::Rename::METHOD => answer::<req::Rename>(r, |p| edit::rename(ws, &p).map(Some)),
            req::DocumentSymbolRequest::METHOD => {
                answer::<req::DocumentSymbolRequest>(r, |p| Ok(navigate::document_symbols(ws, &p.text_document.uri)))
            }
            req::Completion::METHOD => answer::<req::Completion>(r, |p| Ok(complete::completion(ws, &p))),
            req::SemanticTokensFullRequest::METHOD => {
                answer::<req::SemanticTokensFullRequest>(r, |p| Ok(tokens::full(ws, &p.text_document.uri)))
            }
            req::CodeActionRequest::METHOD => answer::<req::CodeActionRequest>(r, |p| Ok(edit::code_actions(ws, &p))),
            req::Formatting::METHOD => answer::<req::Formatting>(r, |p| edit::format(ws, &p.text_document.uri)),
            _ => Err(Failure {
                code: lsp_server::ErrorCode::MethodNotFound as i32,
                message: format!("`{}` is not served", r.method),
            }),
        };
        match result {
            Ok(value) => Response::new_ok(id, value),
            Err(f) => Response::new_err(id, f.code, f.message),
        }
    }
}

/// A notification's parameters; a malformed one is ignored, as the protocol asks.
fn params<N: lsp_types::notification::Notification>(n: Notification) -> Option<N::Params> {
    n.extract(N::METHOD).ok()
}

/// Reads a request's parameters, runs the handler and serialises its result.
fn answer<R: req::Request>(
    r: Request,
    handler: impl FnOnce(R::Params) -> Result<R::Result, Failure>,
) -> Result<serde_json::Value, Failure> {
    let params = match r.extract::<R::Params>(R::METHOD) {
        Ok((_, params)) => params,
        Err(ExtractError::JsonError { error, .. }) => {
            return Err(Failure { code: lsp_server::ErrorCode::InvalidParams as i32, message: error.to_string() });
        }
        Err(ExtractError::MethodMismatch(r)) => {
            return Err(Failure { code: lsp_server::ErrorCode::MethodNotFound as i32, message: r.method });
        }
    };
    let result = handler(params)?;
    serde_json::to_value(result)
        .map_err(|e| Failure { code: lsp_server::ErrorCode::InternalError as i32, message: e.to_string() })
}
