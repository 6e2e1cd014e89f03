//! Editor support end to end: `mechnet lsp` over real pipes (the protocol's framing, its
//! confinement of imports, an orderly exit), Neovim's own language client driving it, and the
//! TextMate grammar naming every keyword the language has.

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// `mechnet lsp`, spoken to over its standard input and output.
struct Server {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl Server {
    fn start(dir: &std::path::Path) -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_mechnet"))
            .args(["lsp", "--stdio"])
            .current_dir(dir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("mechnet lsp starts");
        let stdin = child.stdin.take().expect("stdin");
        let stdout = BufReader::new(child.stdout.take().expect("stdout"));
        Server { child, stdin, stdout }
    }

    fn send(&mut self, message: Value) {
        let body = message.to_string();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).expect("write");
        self.stdin.flush().expect("flush");
    }

    fn receive(&mut self) -> Value {
        let mut length = 0usize;
        loop {
            let mut line = String::new();
            assert!(self.stdout.read_line(&mut line).expect("read") > 0, "the server closed its output");
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            if let Some(n) = line.strip_prefix("Content-Length: ") {
                length = n.parse().expect("a length");
            }
        }
        let mut body = vec![0; length];
        self.stdout.read_exact(&mut body).expect("a body");
        serde_json::from_slice(&body).expect("JSON")
    }

    /// The next message that satisfies `wanted`.
    fn until(&mut self, wanted: impl Fn(&Value) -> bool) -> Value {
        loop {
            let m = self.receive();
            if wanted(&m) {
                return m;
            }
        }
    }
}

#[test]
fn mechnet_lsp_speaks_the_protocol_over_pipes_and_confines_imports() {
    let dir = tempfile::tempdir().expect("tempdir");
    // The project is the folder marked by mechnet.toml; the secret lies outside it.
    let project = dir.path().join("project");
    std::fs::create_dir_all(&project).expect("mkdir");
    std::fs::write(project.join("mechnet.toml"), "").expect("marker");
    std::fs::write(dir.path().join("secret.mnet"), "param leaked = 1\n").expect("secret");
    let file = project.join("car.mnet");
    let text = "import \"../secret.mnet\"\nparam k = 24 kN/m\nnetwork base = spring(k) | damper(1200 N*s/m)\n";
    std::fs::write(&file, text).expect("write");
    let uri = format!("file://{}", file.display());

    let mut server = Server::start(&project);
    server.send(json!({"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"capabilities": {}}}));
    let init = server.until(|m| m["id"] == 1);
    assert_eq!(init["result"]["capabilities"]["documentFormattingProvider"], true, "{init}");
    server.send(json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}));
    let item = json!({"uri": uri, "languageId": "mnet", "version": 1, "text": text});
    server.send(json!({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": item}}));
    let published = server.until(|m| m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri);
    let diagnostics = published["params"]["diagnostics"].as_array().expect("diagnostics");
    assert_eq!(diagnostics.len(), 1, "{published}");
    assert_eq!(diagnostics[0]["range"]["start"], json!({"line": 0, "character": 7}));
    assert!(diagnostics[0]["message"].as_str().expect("message").contains("outside"), "{published}");

    // A document that imports a file not on disk: refused until a buffer of it is open.
    let uses = format!("file://{}", project.join("uses.mnet").display());
    let parts = format!("file://{}", project.join("parts.mnet").display());
    let item = json!({"uri": uses, "languageId": "mnet", "version": 1, "text": "import \"parts.mnet\"\nnetwork n = spring(k)\n"});
    server.send(json!({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": item}}));
    let published = server.until(|m| m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uses);
    assert!(
        published["params"]["diagnostics"][0]["message"].as_str().is_some_and(|m| m.contains("cannot read")),
        "{published}"
    );
    let item = json!({"uri": parts, "languageId": "mnet", "version": 1, "text": "param k = 24 kN/m\n"});
    server.send(json!({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": item}}));
    let published = server.until(|m| m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uses);
    assert_eq!(published["params"]["diagnostics"], json!([]), "the unsaved buffer is read: {published}");

    let at = json!({"textDocument": {"uri": uri}, "position": {"line": 2, "character": 9}});
    server.send(json!({"jsonrpc": "2.0", "id": 2, "method": "textDocument/hover", "params": at}));
    let hover = server.until(|m| m["id"] == 2);
    let value = hover["result"]["contents"]["value"].as_str().expect("markdown");
    assert!(value.contains("(1200*s + 24000) / s") && value.contains("static stiffness 24000 N/m"), "{hover}");

    server.send(json!({"jsonrpc": "2.0", "id": 3, "method": "shutdown", "params": null}));
    server.until(|m| m["id"] == 3);
    server.send(json!({"jsonrpc": "2.0", "method": "exit", "params": null}));
    let status = server.child.wait().expect("it exits");
    assert!(status.success(), "an orderly exit: {status:?}");
}

#[test]
fn mechnet_lsp_fails_when_the_client_exits_without_shutdown() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut server = Server::start(dir.path());
    server.send(json!({"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"capabilities": {}}}));
    server.until(|m| m["id"] == 1);
    server.send(json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}));
    server.send(json!({"jsonrpc": "2.0", "method": "exit", "params": null}));
    let status = server.child.wait().expect("it exits");
    assert_eq!(status.code(), Some(2), "`exit` before `shutdown` is a broken protocol");
}

/// The Lua that Neovim runs: its built-in client starts `mechnet lsp` on the open buffer, waits
/// for diagnostics, asks for a hover and a definition, stops the server, and writes what it got
/// (and the server's exit code) as JSON.
const NEOVIM_SCRIPT: &str = r#"
local bin, out_path = os.getenv("MECHNET_BIN"), os.getenv("MECHNET_OUT")
local buf = vim.api.nvim_get_current_buf()
local exit_code = vim.NIL
local id = vim.lsp.start_client({
  name = "mechnet",
  cmd = { bin, "lsp" },
  root_dir = vim.fn.getcwd(),
  on_exit = function(code) exit_code = code end,
})
vim.lsp.buf_attach_client(buf, id)
local out = {}
vim.wait(30000, function() return #vim.diagnostic.get(buf) > 0 end, 50)
out.diagnostics = {}
for _, d in ipairs(vim.diagnostic.get(buf)) do
  table.insert(out.diagnostics, { lnum = d.lnum, col = d.col, message = d.message, severity = d.severity })
end
local client = vim.lsp.get_client_by_id(id)
local uri = vim.uri_from_bufnr(buf)
local function ask(method, line, character)
  local r = client.request_sync(method, { textDocument = { uri = uri }, position = { line = line, character = character } }, 30000, buf)
  return r and r.result or vim.NIL
end
out.hover = ask("textDocument/hover", 4, 9)
out.definition = ask("textDocument/definition", 4, 22)
client.stop()
vim.wait(30000, function() return exit_code ~= vim.NIL end, 50)
out.exit_code = exit_code
vim.fn.writefile({ vim.fn.json_encode(out) }, out_path)
vim.cmd("qa!")
"#;

#[test]
fn neovims_client_reads_diagnostics_a_hover_and_a_definition() {
    if Command::new("nvim").arg("--version").output().is_err() {
        assert!(std::env::var_os("MECHNET_REQUIRE_NVIM").is_none(), "CI installs Neovim: `apt-get install neovim`");
        eprintln!("skipped: no `nvim` on PATH (CI installs it)");
        return;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("car.mnet");
    let text = "param k  = 24 kN/m\nparam c  = 1200 N*s/m\nparam kt = 70 kN/m\n\nnetwork base = spring(k) | damper(c)\n\nvehicle car = quarter_car {\n  sprung_mass    = 63 kg\n  unsprung_mass  = 12 kg\n  tyre_stiffness = kt\n  strut          = bsae\n}\n";
    std::fs::write(&file, text).expect("write");
    std::fs::write(dir.path().join("mechnet.toml"), "").expect("marker");
    let script = dir.path().join("drive.lua");
    std::fs::write(&script, NEOVIM_SCRIPT).expect("script");
    let out = dir.path().join("out.json");
    let mut nvim = Command::new("nvim")
        .args(["--headless", "--clean", "-n"])
        .arg(&file)
        .arg("-c")
        .arg(format!("luafile {}", script.display()))
        .current_dir(dir.path())
        .env("MECHNET_BIN", env!("CARGO_BIN_EXE_mechnet"))
        .env("MECHNET_OUT", &out)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .spawn()
        .expect("nvim starts");
    let clock = Instant::now();
    while nvim.try_wait().expect("wait").is_none() {
        if clock.elapsed() > Duration::from_secs(120) {
            let _ = nvim.kill();
            panic!("Neovim did not finish within 120 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let got: Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("Neovim wrote its findings")).expect("JSON");
    let diagnostics = got["diagnostics"].as_array().expect("diagnostics");
    assert_eq!(diagnostics.len(), 1, "{got}");
    assert_eq!((diagnostics[0]["lnum"].as_u64(), diagnostics[0]["col"].as_u64()), (Some(10), Some(19)), "{got}");
    assert!(diagnostics[0]["message"].as_str().is_some_and(|m| m.contains("bsae")), "{got}");
    let hover = got["hover"]["contents"]["value"].as_str().expect("a hover");
    assert!(hover.contains("Q(s) = (c*s + k) / s") && hover.contains("**positive-real**"), "{hover}");
    assert_eq!(got["definition"]["range"]["start"], json!({"line": 0, "character": 6}), "{got}");
    assert!(got["definition"]["uri"].as_str().is_some_and(|u| u.ends_with("/car.mnet")), "{got}");
    assert_eq!(got["exit_code"], 0, "the server exits cleanly when Neovim stops it: {got}");
}

#[test]
fn the_textmate_grammar_names_every_keyword_model_and_measure() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../editors/vscode/syntaxes/mnet.tmLanguage.json");
    let grammar: Value = serde_json::from_str(&std::fs::read_to_string(path).expect("the grammar")).expect("JSON");
    let words = |rule: &str| -> Vec<String> {
        let pattern = grammar["repository"][rule]["match"].as_str().expect("a match");
        let inner = pattern.trim_start_matches("\\b(").trim_end_matches(")\\b");
        inner.split('|').map(str::to_owned).collect()
    };
    let mut keywords = words("keyword");
    keywords.extend(words("element"));
    for k in mechnet::ast_keywords() {
        assert!(keywords.iter().any(|w| w == k), "the grammar highlights the keyword `{k}`");
    }
    let models = words("model");
    for m in mechnet::stages::network::VehicleModel::ALL {
        assert!(models.iter().any(|w| w == m.keyword()), "the grammar highlights the model `{}`", m.keyword());
    }
    let mut measures: Vec<String> = mechnet::stages::network::every_measure().map(str::to_owned).collect();
    measures.sort();
    let mut highlighted = words("measure");
    highlighted.sort();
    assert_eq!(highlighted, measures, "the grammar's measures are the language's");
}
