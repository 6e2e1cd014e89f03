//! Files and streams at their edges: failed and closed standard output, devices and FIFOs as
//! input, output files replaced atomically and never over an input, the diagnostics cap.

mod common;

use std::path::{Path, PathBuf};
use std::process::Stdio;

use common::{mechnet, root};

fn scratch(tag: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("streams-{tag}"));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_full_disk_on_stdout_is_an_io_error_with_exit_2() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let out = std::process::Command::new(assert_cmd::cargo::cargo_bin("mechnet"))
        .current_dir(root())
        .args(["compile", "networks/fsae.mnet"])
        .stdout(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("error[io]: cannot write to standard output"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_closed_pipe_ends_the_run_quietly() {
    let bin = assert_cmd::cargo::cargo_bin("mechnet");
    let mut child = std::process::Command::new(bin)
        .current_dir(root())
        .args(["simulate", "networks/fsae.mnet", "--vehicle", "series_quarter", "--road", "hump"])
        .args(["--json", "--histories"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The reader goes away before anything is written, as `| head -c 0` would.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.is_empty(), "{err}");
}

#[test]
fn endless_devices_are_refused_at_the_size_cap() {
    for device in ["/dev/zero", "/dev/urandom"] {
        let out = mechnet().args(["compile", device]).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{device}: {err}");
        assert!(err.contains("longer than"), "{device}: {err}");
    }
    // As a logged road's table: outside the project, and, with the root widened to hold it,
    // not a file.
    let dir = scratch("device-table");
    let file = dir.join("road.mnet");
    std::fs::write(&file, "road r = table(\"/dev/zero\")\n").unwrap();
    let out = mechnet().arg("compile").arg(&file).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot read `/dev/zero`") && err.contains("outside the project root"), "{err}");
    let out = mechnet().args(["compile", "--root", "/"]).arg(&file).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot read `/dev/zero`") && err.contains("not a regular file"), "{err}");
}

#[test]
fn a_fifo_without_a_writer_times_out_instead_of_blocking() {
    let dir = scratch("fifo");
    let fifo = dir.join("nobody-writes.mnet");
    let _ = std::fs::remove_file(&fifo);
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let out = mechnet().arg("compile").arg(&fifo).timeout(std::time::Duration::from_secs(60)).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("did not finish within"), "{err}");
}

#[test]
fn output_files_never_replace_an_input_and_are_written_whole() {
    let dir = scratch("outputs");
    let source = dir.join("car.mnet");
    let text = std::fs::read_to_string(root().join("networks/fsae.mnet")).unwrap();
    std::fs::write(&source, &text).unwrap();
    std::fs::copy(root().join("networks/kerb.csv"), dir.join("kerb.csv")).unwrap();
    let run = |csv: &Path| {
        mechnet()
            .arg("simulate")
            .arg(&source)
            .args(["--vehicle", "base_quarter", "--road", "hump", "--until", "0.1s", "--csv"])
            .arg(csv)
            .output()
            .unwrap()
    };
    for input in [source.clone(), dir.join("kerb.csv"), dir.join(".").join("car.mnet")] {
        let out = run(&input);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("is an input of this run"), "{err}");
    }
    assert_eq!(std::fs::read_to_string(&source).unwrap(), text, "the input is untouched");

    // A good write replaces the old file whole and leaves no temporary file behind.
    let csv = dir.join("out.csv");
    std::fs::write(&csv, "old").unwrap();
    assert_eq!(run(&csv).status.code(), Some(0));
    let written = std::fs::read_to_string(&csv).unwrap();
    assert!(written.starts_with("t (s),base_quarter:zs (m)"), "{written}");
    assert_eq!(written.lines().count(), 102);
    let names: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");

    // A write that fails keeps the old file.
    let missing = dir.join("no-such-folder").join("out.csv");
    let out = run(&missing);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot write"));
}

#[test]
fn every_diagnostic_counts_towards_the_cap() {
    let dir = scratch("cap");
    let file = dir.join("undefined.mnet");
    let text: String = (0..20_000).map(|i| format!("network n{i} = spring(undefined{i})\n")).collect();
    std::fs::write(&file, text).unwrap();
    let out = mechnet().arg("compile").arg(&file).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(err.matches("error[undefined-name]").count(), 100, "{}", &err[..2000]);
    assert!(err.contains("error[limit]: too many errors; stopped after the first 100 (19900 more not shown)"));
    assert!(err.len() < 100_000, "{} bytes of diagnostics", err.len());
}

#[test]
fn plots_of_empty_or_degenerate_ranges_are_refused_in_time() {
    let dir = scratch("plots");
    let svg = dir.join("p.svg");
    let grids: [&[&str]; 6] = [
        &["--hz", "0"],
        &["--hz", "0,0"],
        &["--hz", "1e-10"],
        &["--hz", "1e40"],
        &["--hz-log", "1e-300:1e-299:3"],
        &["--hz", "3"],
    ];
    for grid in grids {
        let out = mechnet()
            .args(["analyze", "networks/fsae.mnet", "--vehicle", "base_quarter", "--plot"])
            .arg(&svg)
            .args(grid)
            .timeout(std::time::Duration::from_secs(30))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        // One frequency (3 Hz) plots; the others have nothing a log axis can show.
        let expected = if grid[1] == "3" { 0 } else { 2 };
        assert_eq!(out.status.code(), Some(expected), "{grid:?}: {err}");
        if expected == 2 {
            assert!(err.contains("--plot"), "{grid:?}: {err}");
        }
    }
}

#[test]
fn a_dash_reads_standard_input_and_csv_dash_writes_standard_output() {
    let text = std::fs::read_to_string(common::root().join("networks/fsae.mnet")).unwrap();
    let out = mechnet().args(["compile", "-", "--network", "parallel"]).write_stdin(text.clone()).output().unwrap();
    // Tables are relative to the current directory for standard input: run where kerb.csv is.
    let from_networks = |args: &[&str], stdin: &str| {
        let mut c = mechnet();
        c.current_dir(common::root().join("networks"));
        c.args(args).write_stdin(stdin.to_owned()).output().unwrap()
    };
    assert_eq!(out.status.code(), Some(2), "kerb.csv is not in the workspace root");
    let out = from_networks(&["compile", "-", "--network", "parallel"], &text);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("parallel: series-parallel"));
    let bad = from_networks(&["compile", "-"], "network a = spring(q)\n");
    assert!(String::from_utf8_lossy(&bad.stderr).contains("<stdin>:1:20"), "{}", String::from_utf8_lossy(&bad.stderr));
    // The CSV alone on standard output, its header with units.
    let args =
        ["simulate", "fsae.mnet", "--vehicle", "base_quarter", "--road", "hump", "--until", "0.1s", "--csv", "-"];
    let out = from_networks(&args, "");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = String::from_utf8(out.stdout).unwrap();
    assert!(csv.starts_with("t (s),base_quarter:zs (m),base_quarter:zs_acc (m/s^2),"), "{csv}");
    assert_eq!(csv.lines().count(), 102);
    assert!(!common::root().join("networks/-").exists());
}

#[test]
fn errors_with_json_are_also_json_on_standard_output() {
    let out = mechnet()
        .args(["compile", "-", "--json"])
        .write_stdin("param k = 24 kN/m\nnetwork a = spring(µq)\n")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("error["), "text stays on stderr");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["schema"], "mechnet/1");
    let d = &v["diagnostics"][0];
    assert_eq!(d["severity"], "error");
    assert_eq!(d["file"], "<stdin>");
    assert_eq!((d["line"].as_u64(), d["column"].as_u64()), (Some(2), Some(20)), "{d}");
    for key in ["code", "message", "end_line", "end_column", "help"] {
        assert!(d.get(key).is_some(), "{key} missing from {d}");
    }
    // A command-line error has no location, and says so with nulls.
    let out = mechnet().args(["analyze", "networks/fsae.mnet", "--hz", "x", "--json"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["diagnostics"][0]["code"], "bad-request");
    assert!(v["diagnostics"][0]["line"].is_null());
    // Without --json, standard output stays empty.
    let out = mechnet().args(["analyze", "networks/fsae.mnet", "--hz", "x"]).output().unwrap();
    assert!(out.stdout.is_empty());
}

#[test]
fn a_file_that_is_not_utf8_is_located_by_line_and_column() {
    let dir = std::env::temp_dir().join(format!("mechnet-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("latin1.mnet");
    std::fs::write(&file, b"param k = 24 kN/m\nnetwork a = spring(k) # r\xe9sum\xe9\n").unwrap();
    let out = mechnet().args(["compile", file.to_str().unwrap(), "--json"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    // Its path and the position, never its text.
    assert!(err.contains("latin1.mnet: it is not UTF-8 text (an invalid byte at line 2, column 26)"), "{err}");
    assert!(!err.contains("network a") && !err.contains("sum"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["diagnostics"][0]["message"].as_str().unwrap().contains("line 2, column 26"), "{v}");
    std::fs::remove_dir_all(&dir).unwrap();
}
