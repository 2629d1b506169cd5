//! An in-process client for `htnc::lsp::serve` over an `lsp_server::Connection` pair.

use std::path::{Path, PathBuf};
use std::thread::JoinHandle;
use std::time::Duration;

use lsp_server::{Connection, Message, Notification, Request, RequestId};
use serde_json::{Value, json};

/// A server on its own thread and the client end of its connection.
pub struct TestServer {
    client: Connection,
    thread: Option<JoinHandle<()>>,
    next: i32,
    /// The folder served, and its URI.
    pub root: PathBuf,
    pub root_uri: String,
    /// Every `publishDiagnostics` received, in order.
    pub published: Vec<Value>,
}

/// The `file:` URI of a path (ASCII paths only, as the scratch folders are).
pub fn uri(path: &Path) -> String {
    format!("file://{}", path.display())
}

impl TestServer {
    /// Starts a server on `root` and completes the handshake.
    pub fn start(root: &Path) -> TestServer {
        let (server, client) = Connection::memory();
        let thread = std::thread::spawn(move || {
            htnc::lsp::serve(&server, htnc::Hooks::builtin()).expect("the server stops cleanly");
        });
        let root_uri = uri(root);
        let mut s = TestServer {
            client,
            thread: Some(thread),
            next: 0,
            root: root.to_path_buf(),
            root_uri,
            published: Vec::new(),
        };
        let init = json!({
            "processId": null,
            "rootUri": s.root_uri,
            "capabilities": {},
            "workspaceFolders": [{ "uri": s.root_uri, "name": "root" }],
        });
        let caps = s.request("initialize", init);
        assert!(caps["capabilities"]["hoverProvider"] == true, "{caps}");
        s.notify("initialized", json!({}));
        // The workspace is read once the handshake is over: let it finish first.
        s.sync();
        s
    }

    /// Sends a request and waits for its response: the result, or `{"error": …}`.
    pub fn request(&mut self, method: &str, params: Value) -> Value {
        self.next += 1;
        let id = RequestId::from(self.next);
        let request = Request::new(id.clone(), method.to_string(), params);
        self.client.sender.send(Message::Request(request)).expect("send");
        loop {
            match self.receive() {
                Message::Response(r) if r.id == id => {
                    return match r.response_result {
                        Err(e) => json!({ "error": e.message }),
                        Ok(v) => v,
                    };
                }
                _ => {}
            }
        }
    }

    /// Sends a notification.
    pub fn notify(&mut self, method: &str, params: Value) {
        let n = Notification::new(method.to_string(), params);
        self.client.sender.send(Message::Notification(n)).expect("send");
    }

    fn receive(&mut self) -> Message {
        let message = self.client.receiver.recv_timeout(Duration::from_secs(60)).expect("the server answers");
        if let Message::Notification(n) = &message
            && n.method == "textDocument/publishDiagnostics"
        {
            self.published.push(n.params.clone());
        }
        message
    }

    /// Waits until the server has handled everything sent so far: it answers requests in
    /// order, after publishing what earlier notifications changed.
    pub fn sync(&mut self) {
        self.request("textDocument/documentSymbol", json!({ "textDocument": { "uri": "file:///sync.htn" } }));
    }

    /// The last diagnostics published for a URI since `after` (a count of publications), once
    /// the server has caught up.
    pub fn diagnostics(&mut self, uri: &str, after: usize) -> Vec<Value> {
        self.sync();
        let p = self.published[after.min(self.published.len())..].iter().rev().find(|p| p["uri"] == uri);
        let p = p.unwrap_or_else(|| panic!("no diagnostics published for {uri}"));
        p["diagnostics"].as_array().cloned().unwrap_or_default()
    }

    /// Opens a document with this text.
    pub fn open(&mut self, uri: &str, text: &str) -> usize {
        let mark = self.published.len();
        let doc = json!({ "uri": uri, "languageId": "htn", "version": 1, "text": text });
        self.notify("textDocument/didOpen", json!({ "textDocument": doc }));
        mark
    }

    /// Replaces a range of an open document.
    pub fn edit(&mut self, uri: &str, version: i32, range: Value, text: &str) -> usize {
        let mark = self.published.len();
        let change = json!({ "range": range, "text": text });
        self.notify(
            "textDocument/didChange",
            json!({ "textDocument": { "uri": uri, "version": version }, "contentChanges": [change] }),
        );
        mark
    }

    /// Replaces the root URI in a value with `ROOT` and sorts its objects' keys (a workspace
    /// edit's files are a hash map), for snapshots.
    pub fn redact(&self, v: &Value) -> Value {
        fn sorted(v: Value) -> Value {
            match v {
                Value::Object(map) => {
                    let mut entries: Vec<(String, Value)> = map.into_iter().collect();
                    entries.sort_by(|a, b| a.0.cmp(&b.0));
                    Value::Object(entries.into_iter().map(|(k, v)| (k, sorted(v))).collect())
                }
                Value::Array(items) => Value::Array(items.into_iter().map(sorted).collect()),
                other => other,
            }
        }
        sorted(serde_json::from_str(&v.to_string().replace(&self.root_uri, "ROOT")).expect("JSON"))
    }
}

impl Drop for TestServer {
    fn drop(&mut self) {
        if std::thread::panicking() {
            return;
        }
        self.request("shutdown", Value::Null);
        self.notify("exit", Value::Null);
        if let Some(t) = self.thread.take() {
            t.join().expect("the server thread ends");
        }
    }
}

/// A position `{line, character}` (0-based).
pub fn at(line: u32, character: u32) -> Value {
    json!({ "line": line, "character": character })
}

/// The position of the `nth` occurrence (0-based) of `needle` in `text`, plus `plus` columns.
pub fn find(text: &str, needle: &str, nth: usize, plus: u32) -> Value {
    let offset = text.match_indices(needle).nth(nth).unwrap_or_else(|| panic!("{needle} #{nth}")).0;
    let line = text[..offset].matches('\n').count() as u32;
    let column = text[..offset].rfind('\n').map_or(offset, |nl| offset - nl - 1) as u32;
    at(line, column + plus)
}
