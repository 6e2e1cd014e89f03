//! The protocol loop: capabilities, notifications that change documents, requests answered
//! from the world.

use lsp_server::{Connection, ErrorCode, Message, Notification, Request, Response};
use lsp_types::notification::{
    DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, Exit, Notification as _, PublishDiagnostics,
};
use lsp_types::request::{
    Completion, DocumentSymbolRequest, Formatting, GotoDefinition, HoverRequest, PrepareRenameRequest, References,
    Rename, Request as _, Shutdown,
};
use lsp_types::{
    CompletionOptions, CompletionResponse, DocumentSymbolResponse, GotoDefinitionResponse, HoverProviderCapability,
    OneOf, PrepareRenameResponse, RenameOptions, ServerCapabilities, TextDocumentSyncCapability, TextDocumentSyncKind,
    TextEdit, Url,
};
use serde_json::Value;

use crate::world::World;

/// Why the server stopped before an orderly exit.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// The client broke the protocol (e.g. closed the stream without `shutdown`).
    #[error("the language client broke the protocol: {0}")]
    Protocol(#[from] lsp_server::ProtocolError),
    /// The client said `exit` without asking the server to shut down first.
    #[error("the language client said `exit` before `shutdown`")]
    ExitBeforeShutdown,
    /// The client closed the stream without asking the server to shut down.
    #[error("the language client closed the connection without `shutdown`")]
    Closed,
    /// A message could not be sent: the client has gone.
    #[error("the language client has gone: {0}")]
    Gone(String),
    /// The output could not be flushed when the server stopped.
    #[error("cannot finish writing to the client: {0}")]
    Io(#[from] std::io::Error),
}

/// Serves over standard input and output until the client says `exit`.
pub fn stdio(world: World) -> Result<(), ServeError> {
    let (connection, threads) = Connection::stdio();
    serve(&connection, world)?;
    drop(connection);
    threads.join()?;
    Ok(())
}

/// What the server can do.
fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        text_document_sync: Some(TextDocumentSyncCapability::Kind(TextDocumentSyncKind::FULL)),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        definition_provider: Some(OneOf::Left(true)),
        references_provider: Some(OneOf::Left(true)),
        rename_provider: Some(OneOf::Right(RenameOptions {
            prepare_provider: Some(true),
            work_done_progress_options: Default::default(),
        })),
        document_symbol_provider: Some(OneOf::Left(true)),
        document_formatting_provider: Some(OneOf::Left(true)),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(vec![" ".into(), "(".into(), "=".into()]),
            ..Default::default()
        }),
        ..Default::default()
    }
}

/// Serves `connection` until the client says `exit`: the initialisation handshake, then every
/// message in order. A request that fails gets an error response; none stops the server.
pub fn serve(connection: &Connection, mut world: World) -> Result<(), ServeError> {
    let capabilities = serde_json::to_value(capabilities()).expect("capabilities serialise");
    connection.initialize(capabilities)?;
    let send = |m: Message| connection.sender.send(m).map_err(|e| ServeError::Gone(e.to_string()));
    let mut shut_down = false;
    for message in &connection.receiver {
        match message {
            Message::Request(request) if request.method == Shutdown::METHOD => {
                shut_down = true;
                send(Message::Response(Response::new_ok(request.id, Value::Null)))?;
            }
            Message::Request(request) if shut_down => {
                let message = "the server is shutting down: it answers nothing after `shutdown`".to_owned();
                send(Message::Response(Response::new_err(request.id, ErrorCode::InvalidRequest as i32, message)))?;
            }
            Message::Request(request) => send(Message::Response(respond(&world, request)))?,
            Message::Notification(n) if n.method == Exit::METHOD => {
                return if shut_down { Ok(()) } else { Err(ServeError::ExitBeforeShutdown) };
            }
            Message::Notification(n) => {
                if notify(&mut world, n) {
                    for params in world.diagnostics() {
                        let value = serde_json::to_value(params).expect("diagnostics serialise");
                        send(Message::Notification(Notification::new(PublishDiagnostics::METHOD.into(), value)))?;
                    }
                }
            }
            Message::Response(_) => {}
        }
    }
    // The client closed the stream: an orderly end once it has asked the server to shut down.
    if shut_down { Ok(()) } else { Err(ServeError::Closed) }
}

/// Applies a notification; whether it changed a document.
fn notify(world: &mut World, n: Notification) -> bool {
    match n.method.as_str() {
        DidOpenTextDocument::METHOD => match serde_json::from_value::<lsp_types::DidOpenTextDocumentParams>(n.params) {
            Ok(p) => {
                world.set(p.text_document.uri, p.text_document.text);
                true
            }
            Err(_) => false,
        },
        DidChangeTextDocument::METHOD => {
            match serde_json::from_value::<lsp_types::DidChangeTextDocumentParams>(n.params) {
                // Full synchronisation: the last change is the whole text.
                Ok(mut p) => match p.content_changes.pop() {
                    Some(change) => {
                        world.set(p.text_document.uri, change.text);
                        true
                    }
                    None => false,
                },
                Err(_) => false,
            }
        }
        DidCloseTextDocument::METHOD => {
            match serde_json::from_value::<lsp_types::DidCloseTextDocumentParams>(n.params) {
                Ok(p) => {
                    world.close(&p.text_document.uri);
                    true
                }
                Err(_) => false,
            }
        }
        _ => false,
    }
}

/// The response to a request.
fn respond(world: &World, request: Request) -> Response {
    let id = request.id.clone();
    match answer(world, request) {
        Ok(value) => Response::new_ok(id, value),
        Err((code, message)) => Response::new_err(id, code as i32, message),
    }
}

type Answer = Result<Value, (ErrorCode, String)>;

fn answer(world: &World, request: Request) -> Answer {
    fn params<P: serde::de::DeserializeOwned>(r: Request) -> Result<P, (ErrorCode, String)> {
        serde_json::from_value(r.params).map_err(|e| (ErrorCode::InvalidParams, e.to_string()))
    }
    fn json(v: impl serde::Serialize) -> Answer {
        Ok(serde_json::to_value(v).expect("responses serialise"))
    }
    let analysis = |uri: &Url| {
        world.analysis(uri).ok_or_else(|| (ErrorCode::InvalidParams, format!("{uri} is not open: open it first")))
    };
    match request.method.as_str() {
        HoverRequest::METHOD => {
            let p: lsp_types::HoverParams = params(request)?;
            let at = p.text_document_position_params;
            json(crate::hover::hover(analysis(&at.text_document.uri)?, at.position))
        }
        GotoDefinition::METHOD => {
            let p: lsp_types::GotoDefinitionParams = params(request)?;
            let at = p.text_document_position_params;
            let found = crate::navigate::definition(analysis(&at.text_document.uri)?, at.position);
            json(found.map(GotoDefinitionResponse::Scalar))
        }
        References::METHOD => {
            let p: lsp_types::ReferenceParams = params(request)?;
            let at = p.text_document_position;
            let a = analysis(&at.text_document.uri)?;
            json(crate::navigate::references(world, a, at.position, p.context.include_declaration))
        }
        PrepareRenameRequest::METHOD => {
            let p: lsp_types::TextDocumentPositionParams = params(request)?;
            let range = crate::navigate::prepare_rename(analysis(&p.text_document.uri)?, p.position);
            json(range.map(PrepareRenameResponse::Range))
        }
        Rename::METHOD => {
            let p: lsp_types::RenameParams = params(request)?;
            let at = p.text_document_position;
            let a = analysis(&at.text_document.uri)?;
            let edit = crate::navigate::rename(world, a, at.position, &p.new_name)
                .map_err(|e| (ErrorCode::InvalidParams, e.to_string()))?;
            json(edit)
        }
        DocumentSymbolRequest::METHOD => {
            let p: lsp_types::DocumentSymbolParams = params(request)?;
            json(DocumentSymbolResponse::Nested(crate::navigate::symbols(analysis(&p.text_document.uri)?)))
        }
        Completion::METHOD => {
            let p: lsp_types::CompletionParams = params(request)?;
            let at = p.text_document_position;
            json(CompletionResponse::Array(crate::complete::complete(analysis(&at.text_document.uri)?, at.position)))
        }
        Formatting::METHOD => {
            let p: lsp_types::DocumentFormattingParams = params(request)?;
            let uri = p.text_document.uri;
            let text = world.text(&uri).ok_or_else(|| (ErrorCode::InvalidParams, format!("{uri} is not open")))?;
            json(format_edits(text))
        }
        other => Err((ErrorCode::MethodNotFound, format!("mechnet's language server does not answer `{other}`"))),
    }
}

/// `mechnet fmt`'s layout as one edit of the whole text (none when it is laid out already).
fn format_edits(text: &str) -> Vec<TextEdit> {
    let formatted = mechnet::stages::syntax::format::format(text);
    if formatted == text {
        return Vec::new();
    }
    let index = crate::position::LineIndex::new(text);
    vec![TextEdit::new(index.range(text, 0..text.len()), formatted)]
}
