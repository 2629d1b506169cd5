//! The language server's fixed costs: re-checking `domains/monroe.htn` (with the problem file
//! that uses it) after a one-character edit, answered in process over a connection pair; and
//! the process's resident memory over 10,000 such edits (printed, not asserted).

use std::path::Path;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use lsp_server::{Connection, Message, Notification, Request, RequestId};
use serde_json::{Value, json};

struct Client {
    conn: Connection,
    next: i32,
    version: i32,
    uri: String,
}

impl Client {
    fn request(&mut self, method: &str, params: Value) -> Value {
        self.next += 1;
        let id = RequestId::from(self.next);
        self.conn.sender.send(Message::Request(Request::new(id.clone(), method.to_string(), params))).expect("send");
        loop {
            if let Message::Response(r) = self.conn.receiver.recv().expect("a reply")
                && r.id == id
            {
                return r.response_result.unwrap_or(Value::Null);
            }
        }
    }

    fn notify(&self, method: &str, params: Value) {
        self.conn.sender.send(Message::Notification(Notification::new(method.to_string(), params))).expect("send");
    }

    /// Types or deletes one character at the top of the file, then waits for the re-checked
    /// diagnostics (a request after the change is answered only once the change is handled).
    fn edit(&mut self, insert: bool) {
        self.version += 1;
        let range =
            json!({ "start": { "line": 0, "character": 0 }, "end": { "line": 0, "character": usize::from(!insert) } });
        let change = json!({ "range": range, "text": if insert { ";" } else { "" } });
        self.notify(
            "textDocument/didChange",
            json!({ "textDocument": { "uri": self.uri, "version": self.version }, "contentChanges": [change] }),
        );
        self.request("textDocument/documentSymbol", json!({ "textDocument": { "uri": self.uri } }));
    }
}

fn start() -> Client {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("htnc-bench-lsp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    for f in ["domains/monroe.htn", "examples/monroe-problems.htn"] {
        std::fs::copy(root.join(f), dir.join(Path::new(f).file_name().expect("name"))).expect("copy");
    }
    let (server, conn) = Connection::memory();
    std::thread::spawn(move || htnc::lsp::serve(&server, htnc::Hooks::builtin()));
    let root_uri = format!("file://{}", dir.display());
    let uri = format!("{root_uri}/monroe.htn");
    let mut c = Client { conn, next: 0, version: 1, uri };
    c.request("initialize", json!({ "processId": null, "rootUri": root_uri, "capabilities": {} }));
    c.notify("initialized", json!({}));
    let text = std::fs::read_to_string(dir.join("monroe.htn")).expect("read");
    let doc = json!({ "uri": c.uri, "languageId": "htn", "version": 1, "text": text });
    c.notify("textDocument/didOpen", json!({ "textDocument": doc }));
    c
}

fn resident_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let line = status.lines().find(|l| l.starts_with("VmRSS:")).unwrap_or("VmRSS: 0 kB");
    line.split_whitespace().nth(1).and_then(|n| n.parse().ok()).unwrap_or(0)
}

fn bench(c: &mut Criterion) {
    let mut client = start();
    let mut insert = true;
    c.bench_function("lsp/monroe-recheck-after-one-character", |b| {
        b.iter(|| {
            client.edit(insert);
            insert = !insert;
        })
    });
    // Memory over many edits: measured once, printed for the README.
    for _ in 0..200 {
        client.edit(insert);
        insert = !insert;
    }
    let (before, symbols, started) = (resident_kib(), htnc::ir::Symbol::interned(), Instant::now());
    for i in 0..10_000 {
        client.edit(i % 2 == 0);
    }
    println!(
        "lsp/10000-edits: resident {} KiB before, {} KiB after; {} → {} global symbols; {:.1} ms per edit",
        before,
        resident_kib(),
        symbols,
        htnc::ir::Symbol::interned(),
        started.elapsed().as_secs_f64() * 1000.0 / 10_000.0
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
