//! `mechnet fmt` end to end: a file rewritten in place, `--check` naming what would change
//! and exiting 1 (0 once formatted), standard input to standard output.

mod common;

use common::mechnet;

#[test]
fn fmt_rewrites_checks_and_filters() {
    let dir = std::env::temp_dir().join(format!("mechnet-fmt-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let messy = "param   k=24 kN/m # k\nnetwork n = spring( k )|damper(1 kN*s/m)\n\n\n\nnetwork m=n--n\n";
    let tidy = "param k = 24 kN/m # k\nnetwork n = spring(k) | damper(1 kN*s/m)\n\nnetwork m = n -- n\n";
    let file = dir.join("sub").join("a.mnet");
    std::fs::write(&file, messy).unwrap();
    std::fs::write(dir.join("notes.txt"), messy).unwrap();

    let out = mechnet().args(["fmt", "--check"]).arg(&dir).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("a.mnet: not formatted"));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), messy, "--check changes nothing");

    let out = mechnet().arg("fmt").arg(&dir).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), tidy);
    assert_eq!(std::fs::read_to_string(dir.join("notes.txt")).unwrap(), messy, "only .mnet files");
    let out = mechnet().args(["fmt", "--check"]).arg(&dir).output().unwrap();
    assert_eq!(out.status.code(), Some(0));

    let out = mechnet().args(["fmt", "-"]).write_stdin(messy).output().unwrap();
    assert_eq!((out.status.code(), String::from_utf8(out.stdout).unwrap()), (Some(0), tidy.to_owned()));
    let out = mechnet().args(["fmt", "--check", "-"]).write_stdin(messy).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let out = mechnet().args(["fmt"]).arg(dir.join("missing.mnet")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}
