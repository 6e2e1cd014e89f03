//! No text makes the server fail: every bundled and test file cut at many points (as it is
//! while being typed), and random edits of them, each answered for hover, completion,
//! definition, references, outline and formatting. A panic would end the server's thread,
//! and the client would wait for an answer in vain.

mod support;

use lsp_types::Url;
use proptest::prelude::*;
use serde_json::json;
use support::Client;

/// Every `.mnet` file of `networks/` and `tests/in/`.
fn corpus() -> Vec<(std::path::PathBuf, String)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut out = Vec::new();
    let mut stack = vec![root.join("networks"), root.join("tests/in")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("a folder of the repository") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "mnet") {
                let text = std::fs::read_to_string(&path).expect("UTF-8");
                out.push((path, text));
            }
        }
    }
    out.sort();
    assert!(out.len() > 30, "the corpus is the repository's files: {}", out.len());
    out
}

/// Asks everything at a few positions of `text`, open as `uri`.
fn exercise(client: &mut Client, uri: &Url, version: i32, text: &str) {
    client.change(uri, version, text);
    let lines = text.lines().count().max(1) as u32;
    for line in [0, lines / 3, lines / 2, lines.saturating_sub(1), lines + 3] {
        for character in [0, 3, 9, 200] {
            for method in ["textDocument/hover", "textDocument/completion", "textDocument/definition"] {
                client.at(method, uri, line, character, json!({}));
            }
            let context = json!({"context": {"includeDeclaration": true}});
            client.at("textDocument/references", uri, line, character, context);
            client.at("textDocument/prepareRename", uri, line, character, json!({}));
            client.at("textDocument/rename", uri, line, character, json!({"newName": "renamed_x"}));
        }
    }
    client.request("textDocument/documentSymbol", json!({"textDocument": {"uri": uri}}));
    let options = json!({"tabSize": 2, "insertSpaces": true});
    client.request("textDocument/formatting", json!({"textDocument": {"uri": uri}, "options": options}));
}

#[test]
fn every_file_cut_anywhere_is_answered() {
    let mut client = Client::start();
    for (path, text) in corpus() {
        let uri = Url::from_file_path(&path).expect("absolute");
        client.open(&uri, "");
        let cuts: Vec<usize> = (0..=24).map(|i| text.len() * i / 24).filter(|&c| text.is_char_boundary(c)).collect();
        for (v, cut) in cuts.into_iter().enumerate() {
            exercise(&mut client, &uri, v as i32 + 2, &text[..cut]);
        }
        client.notify("textDocument/didClose", json!({"textDocument": {"uri": uri}}));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_edits_of_a_file_are_answered(
        file in 0usize..1000,
        edits in prop::collection::vec((0usize..100_000, 0usize..12, "[a-z_{}()=|,.0-9 \\n#\"/*é𝑘-]{0,8}"), 1..6),
    ) {
        let corpus = corpus();
        let (path, text) = &corpus[file % corpus.len()];
        let mut text = text.clone();
        for (at, cut, insert) in edits {
            let mut at = at % (text.len() + 1);
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            let mut end = (at + cut).min(text.len());
            while !text.is_char_boundary(end) {
                end += 1;
            }
            text.replace_range(at..end, &insert);
        }
        let mut client = Client::start();
        let uri = Url::from_file_path(path).expect("absolute");
        client.open(&uri, "");
        exercise(&mut client, &uri, 2, &text);
    }
}
