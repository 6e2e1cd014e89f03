//! A language client over an in-memory connection, driving the server on its own thread.

use std::path::Path;
use std::time::Duration;

use lsp_server::{Connection, Message, Notification, Request, RequestId};
use lsp_types::Url;
use serde_json::{Value, json};

pub struct Client {
    connection: Connection,
    server: Option<std::thread::JoinHandle<()>>,
    next: i32,
    /// Diagnostics published, by URI: the last list for each.
    pub published: std::collections::HashMap<Url, Vec<lsp_types::Diagnostic>>,
}

/// Reads files from disk, unconfined (the command line confines them; tests read their own).
fn reader() -> Box<mechnet_lsp::Reader> {
    Box::new(|_document: &Path, wanted: &Path| {
        let bytes = std::fs::read(wanted)?;
        mechnet::Loaded::from_bytes(wanted.display().to_string(), bytes)
    })
}

impl Client {
    pub fn start() -> Client {
        let (server, client) = Connection::memory();
        let handle = std::thread::spawn(move || {
            mechnet_lsp::serve(&server, mechnet_lsp::World::new(reader())).expect("the server exits cleanly");
        });
        let mut c = Client { connection: client, server: Some(handle), next: 1, published: Default::default() };
        let init = c.request("initialize", json!({"capabilities": {}}));
        assert!(init["capabilities"]["hoverProvider"].as_bool().unwrap_or(false), "{init}");
        c.notify("initialized", json!({}));
        c
    }

    pub fn notify(&mut self, method: &str, params: Value) {
        let n = Notification::new(method.to_owned(), params);
        self.connection.sender.send(Message::Notification(n)).expect("send");
    }

    /// Sends a request and returns its result, keeping the notifications that come first;
    /// an error response is returned as `{"error": …}`.
    pub fn request(&mut self, method: &str, params: Value) -> Value {
        let id = RequestId::from(self.next);
        self.next += 1;
        let r = Request::new(id.clone(), method.to_owned(), params);
        self.connection.sender.send(Message::Request(r)).expect("send");
        loop {
            match self.connection.receiver.recv_timeout(Duration::from_secs(60)).expect("the server answers") {
                Message::Response(r) if r.id == id => {
                    return match r.error {
                        // A bug of the server's (a panic it caught) fails every test.
                        Some(e) if e.message.contains("hit a bug") => panic!("{method}: {}", e.message),
                        Some(e) => json!({"error": e.message}),
                        None => r.result.unwrap_or(Value::Null),
                    };
                }
                Message::Notification(n) => self.keep(n),
                _ => {}
            }
        }
    }

    fn keep(&mut self, n: Notification) {
        assert_ne!(n.method, "window/showMessage", "the server reports a bug: {}", n.params);
        if n.method == "textDocument/publishDiagnostics" {
            let p: lsp_types::PublishDiagnosticsParams = serde_json::from_value(n.params).expect("diagnostics");
            self.published.insert(p.uri, p.diagnostics);
        }
    }

    /// Waits for every notification sent so far (a request is answered after them).
    pub fn settle(&mut self) {
        self.request("textDocument/documentSymbol", json!({"textDocument": {"uri": "file:///nowhere.mnet"}}));
    }

    pub fn open(&mut self, uri: &Url, text: &str) {
        let item = json!({"uri": uri, "languageId": "mnet", "version": 1, "text": text});
        self.notify("textDocument/didOpen", json!({"textDocument": item}));
        self.settle();
    }

    pub fn change(&mut self, uri: &Url, version: i32, text: &str) {
        let doc = json!({"uri": uri, "version": version});
        self.notify("textDocument/didChange", json!({"textDocument": doc, "contentChanges": [{"text": text}]}));
        self.settle();
    }

    /// A request at a position of `uri`.
    pub fn at(&mut self, method: &str, uri: &Url, line: u32, character: u32, extra: Value) -> Value {
        let mut params = json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": character}});
        if let (Some(p), Some(e)) = (params.as_object_mut(), extra.as_object()) {
            p.extend(e.clone());
        }
        self.request(method, params)
    }
}

impl Drop for Client {
    fn drop(&mut self) {
        if std::thread::panicking() {
            return;
        }
        self.request("shutdown", Value::Null);
        self.notify("exit", Value::Null);
        if let Some(h) = self.server.take() {
            h.join().expect("the server thread ends without a panic");
        }
    }
}

#[allow(dead_code)] // not every test file asks for positions
/// The line and UTF-16 column of the first occurrence of `needle` in `text` (plus `skip` bytes).
pub fn position_of(text: &str, needle: &str, skip: usize) -> (u32, u32) {
    let at = text.find(needle).unwrap_or_else(|| panic!("{needle:?} in the text")) + skip;
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line = text[..at].matches('\n').count() as u32;
    (line, text[line_start..at].encode_utf16().count() as u32)
}
