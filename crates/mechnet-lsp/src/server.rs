//! The protocol loop: capabilities, notifications that change documents, requests answered
//! from the world.

use lsp_server::{Connection, ErrorCode, Message, Notification, Request, Response};
use lsp_types::notification::{
    DidChangeTextDocument, DidChangeWatchedFiles, DidCloseTextDocument, DidOpenTextDocument, DidSaveTextDocument, Exit,
    Notification as _, PublishDiagnostics, ShowMessage,
};
use lsp_types::request::{
    Completion, DocumentSymbolRequest, Formatting, GotoDefinition, HoverRequest, PrepareRenameRequest, References,
    Rename, Request as _, Shutdown,
};
use lsp_types::{
    CompletionOptions, CompletionResponse, DocumentSymbolResponse, GotoDefinitionResponse, HoverProviderCapability,
    MessageType, OneOf, PrepareRenameResponse, RenameOptions, ServerCapabilities, ShowMessageParams,
    TextDocumentSyncCapability, TextDocumentSyncKind, TextDocumentSyncOptions, TextDocumentSyncSaveOptions, TextEdit,
    Url,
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
        text_document_sync: Some(TextDocumentSyncCapability::Options(TextDocumentSyncOptions {
            open_close: Some(true),
            change: Some(TextDocumentSyncKind::FULL),
            save: Some(TextDocumentSyncSaveOptions::Supported(true)),
            ..Default::default()
        })),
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
            Message::Request(request) => {
                // A request is answered from the documents as they are now.
                if world.is_stale() {
                    publish(&mut world, &send)?;
                }
                send(Message::Response(respond(&world, request)))?;
            }
            Message::Notification(n) if n.method == Exit::METHOD => {
                return if shut_down { Ok(()) } else { Err(ServeError::ExitBeforeShutdown) };
            }
            Message::Notification(n) => notify(&mut world, n),
            Message::Response(_) => {}
        }
        // Changes are compiled once the messages that have arrived are read: a burst of
        // keystrokes costs one compilation.
        if world.is_stale() && connection.receiver.is_empty() {
            publish(&mut world, &send)?;
        }
    }
    // The client closed the stream: an orderly end once it has asked the server to shut down.
    if shut_down { Ok(()) } else { Err(ServeError::Closed) }
}

/// Compiles what changed and sends the diagnostics that changed, and a message for each bug.
fn publish(world: &mut World, send: &dyn Fn(Message) -> Result<(), ServeError>) -> Result<(), ServeError> {
    let changed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| world.diagnostics()));
    let changed = changed.unwrap_or_else(|panic| {
        world.note_bug(format!("publishing diagnostics: {}", panic_message(&panic)));
        Vec::new()
    });
    for params in changed {
        let value = serde_json::to_value(params).expect("diagnostics serialise");
        send(Message::Notification(Notification::new(PublishDiagnostics::METHOD.into(), value)))?;
    }
    for bug in world.take_bugs() {
        let message = ShowMessageParams { typ: MessageType::ERROR, message: bug_report(&bug) };
        let value = serde_json::to_value(message).expect("messages serialise");
        send(Message::Notification(Notification::new(ShowMessage::METHOD.into(), value)))?;
    }
    Ok(())
}

/// Applies a notification that changes the documents (others are ignored, as the protocol
/// allows).
fn notify(world: &mut World, n: Notification) {
    match n.method.as_str() {
        DidOpenTextDocument::METHOD => {
            if let Ok(p) = serde_json::from_value::<lsp_types::DidOpenTextDocumentParams>(n.params) {
                world.set(p.text_document.uri, p.text_document.text);
            }
        }
        DidChangeTextDocument::METHOD => {
            // Full synchronisation: the last change is the whole text.
            if let Ok(mut p) = serde_json::from_value::<lsp_types::DidChangeTextDocumentParams>(n.params)
                && let Some(change) = p.content_changes.pop()
            {
                world.set(p.text_document.uri, change.text);
            }
        }
        DidCloseTextDocument::METHOD => {
            if let Ok(p) = serde_json::from_value::<lsp_types::DidCloseTextDocumentParams>(n.params) {
                world.close(&p.text_document.uri);
            }
        }
        // A file saved, or changed on disk by another program (for clients that watch files):
        // the documents that read it are compiled again.
        DidSaveTextDocument::METHOD => {
            if let Ok(p) = serde_json::from_value::<lsp_types::DidSaveTextDocumentParams>(n.params) {
                world.changed(&p.text_document.uri);
            }
        }
        DidChangeWatchedFiles::METHOD => {
            if let Ok(p) = serde_json::from_value::<lsp_types::DidChangeWatchedFilesParams>(n.params) {
                for change in p.changes {
                    world.changed(&change.uri);
                }
            }
        }
        _ => {}
    }
}

/// The response to a request; a panic while answering (a bug) is an error response, and the
/// server goes on.
fn respond(world: &World, request: Request) -> Response {
    let (id, method) = (request.id.clone(), request.method.clone());
    let answered = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| answer(world, request)));
    match answered {
        Ok(Ok(value)) => Response::new_ok(id, value),
        Ok(Err((code, message))) => Response::new_err(id, code as i32, message),
        Err(panic) => {
            let message = format!("answering `{method}`: {}", panic_message(&panic));
            Response::new_err(id, ErrorCode::InternalError as i32, bug_report(&message))
        }
    }
}

/// What a panic said.
pub(crate) fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    (panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".to_owned())
}

/// The message of a bug in mechnet, for the user.
pub(crate) fn bug_report(what: &str) -> String {
    format!("mechnet's language server hit a bug {what}; please report it with the file")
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
