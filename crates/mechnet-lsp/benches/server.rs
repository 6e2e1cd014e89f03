//! What an editor waits for, through the protocol as a client speaks it: a keystroke in a full
//! car's file (the whole file compiled again and its diagnostics published), a hover on the
//! full car (its exact stability and poles), and a completion.

#[path = "../tests/support/mod.rs"]
mod support;

use lsp_types::Url;
use serde_json::json;

fn main() {
    divan::main();
}

const FULL_CAR: &str = include_str!("../../../networks/fsae_full.mnet");

fn opened() -> (support::Client, Url) {
    let mut client = support::Client::start();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../networks/fsae_full.mnet");
    let uri = Url::from_file_path(path.canonicalize().expect("the bundled file")).expect("a URI");
    client.open(&uri, FULL_CAR);
    (client, uri)
}

#[divan::bench(sample_count = 20)]
fn keystroke_in_a_full_car_file(bencher: divan::Bencher) {
    let (mut client, uri) = opened();
    let mut version = 1;
    bencher.bench_local(|| {
        version += 1;
        // A comment typed at the end: the file is compiled again, its diagnostics published.
        client.change(&uri, version, &format!("{FULL_CAR}# {version}\n"));
    });
}

#[divan::bench(sample_count = 20)]
fn hover_on_a_full_car(bencher: divan::Bencher) {
    let (mut client, uri) = opened();
    let (line, character) = support::position_of(FULL_CAR, "\nvehicle fsae ", 9);
    bencher.bench_local(|| {
        let h = client.at("textDocument/hover", &uri, line, character, json!({}));
        assert!(h["contents"]["value"].as_str().is_some_and(|v| v.contains("Hz")), "{h}");
    });
}

#[divan::bench(sample_count = 20)]
fn keystroke_then_hover_on_a_full_car(bencher: divan::Bencher) {
    let (mut client, uri) = opened();
    let (line, character) = support::position_of(FULL_CAR, "\nvehicle fsae ", 9);
    let mut version = 1;
    bencher.bench_local(|| {
        // Each change compiles the file anew, so the hover certifies the car's poles anew.
        version += 1;
        client.change(&uri, version, &format!("{FULL_CAR}# {version}\n"));
        let h = client.at("textDocument/hover", &uri, line, character, json!({}));
        assert!(h["contents"]["value"].as_str().is_some_and(|v| v.contains("Hz")), "{h}");
    });
}

#[divan::bench(sample_count = 20)]
fn completion_of_a_field(bencher: divan::Bencher) {
    let (mut client, uri) = opened();
    let (line, _) = support::position_of(FULL_CAR, "\nvehicle fsae ", 1);
    bencher.bench_local(|| client.at("textDocument/completion", &uri, line + 1, 2, json!({})));
}
