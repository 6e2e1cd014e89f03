//! Outputs that mean what they say: `--csv -` on every command that writes CSV, `list` naming
//! every block, a SPICE deck that shows its sweep when run as it is, annotation paths as the
//! repository names them, and one file for one sweep.

mod common;

use std::path::Path;

use common::{mechnet, root};

fn run_in(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = mechnet().current_dir(dir).args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn csv_to_standard_output_is_the_csv_alone_and_no_file_named_dash() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("outputs-dash");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for file in ["sweep.mnet", "search.mnet"] {
        std::fs::copy(root().join("networks").join(file), dir.join(file)).unwrap();
    }
    let (code, out, err) = run_in(&dir, &["sweep", "sweep.mnet", "--csv", "-"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.starts_with("\"k (N/m)\",\"b (kg)\",\"stable\",\"J1 (m/s^2)\""), "{out}");
    assert_eq!(out.lines().count(), 1 + 5 * 5, "{out}");
    let (code, out, err) = run_in(&dir, &["search", "search.mnet", "--csv", "-"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        out.starts_with("search,rank,objective,value,improvement_percent,constraints,constraint_values,network\n"),
        "{out}"
    );
    // The constraint as written in one column, its value, a number, in the next.
    let first = out.lines().nth(1).expect("a ranked row");
    let quoted: Vec<&str> = first.split('"').collect();
    let (text, value) = (quoted[5], quoted[7]);
    assert!(text.starts_with("J3 <= ") && !text.contains(" = "), "{first}");
    assert!(value.parse::<f64>().is_ok_and(f64::is_finite), "{first}");
    assert!(!dir.join("-").exists(), "no file named `-`");
}

#[test]
fn list_names_searches_and_sweeps_as_studies() {
    for (file, name, kind) in
        [("networks/search.mnet", "best_strut", "search"), ("networks/sweep.mnet", "k_and_b", "sweep")]
    {
        let (code, out, err) = run_in(&root(), &["list", file, "--json"]);
        assert_eq!(code, Some(0), "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let studies = v["studies"].as_array().unwrap();
        assert!(studies.iter().any(|s| s["name"] == name && s["kind"] == kind), "{file}: {studies:?}");
        let (_, text, _) = run_in(&root(), &["list", file]);
        assert!(text.contains(&format!("studies\n  {name}  {kind}")), "{text}");
    }
}

#[test]
fn a_spice_deck_run_as_it_is_shows_its_sweep() {
    let (code, deck, err) = run_in(&root(), &["export", "networks/fsae.mnet", "--network", "series", "--to", "spice"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(deck.contains("print v(") && !deck.contains("wrdata"), "{deck}");
    let (_, deck, _) =
        run_in(&root(), &["export", "networks/fsae.mnet", "--network", "series", "--to", "spice", "--wrdata", "x.txt"]);
    assert!(deck.contains("wrdata x.txt") && !deck.contains("print v("), "{deck}");
}

#[test]
fn annotations_name_files_from_the_repository_root_and_one_csv_is_one_sweep() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("outputs-github");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("mechnet.toml"), "").unwrap();
    std::fs::write(
        dir.join("sub/a.mnet"),
        "network a = spring(1 kN/m)\ncheck c {\n  static_stiffness(a) == 2 kN/m ± 1 %\n}\n",
    )
    .unwrap();
    let (code, out, _) = run_in(&dir, &["check", ".", "--format", "github"]);
    assert_eq!(code, Some(1));
    assert!(out.contains("::error file=sub/a.mnet,line=3"), "{out}");
    assert!(!out.contains("file=./"), "{out}");
    // Two sweeps and one `--csv`: which one is asked, not the first written.
    let text = std::fs::read_to_string(root().join("networks/sweep.mnet")).unwrap();
    let second = "sweep again {\n  vehicle = new\n  vary    = k 20 kN/m .. 28 kN/m in 3\n  measure = J1\n}\n";
    std::fs::write(dir.join("two.mnet"), format!("{text}{second}")).unwrap();
    let (code, _, err) = run_in(&dir, &["sweep", "two.mnet", "--csv", "rows.csv"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--csv writes one sweep, and this run has 2: `k_and_b`, `again`"), "{err}");
    assert!(!dir.join("rows.csv").exists());
    let (code, _, err) = run_in(&dir, &["sweep", "two.mnet", "--csv", "rows.csv", "--study", "again"]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(std::fs::read_to_string(dir.join("rows.csv")).unwrap().lines().count(), 1 + 3);
}
