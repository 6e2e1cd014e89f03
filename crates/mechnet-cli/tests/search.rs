//! `mechnet search` and `mechnet merge` end to end: the bundled search, its shards merged
//! through files into the unsharded ranking, CSV, and the exit codes.

mod common;

use common::{mechnet, root};

fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let out = mechnet().current_dir(root()).args(args).output().unwrap();
    (out.status.code(), String::from_utf8(out.stdout).unwrap(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// The JSON with its wall times taken out (they differ from run to run).
fn without_seconds(text: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    for s in v["searches"].as_array_mut().unwrap() {
        s.as_object_mut().unwrap().remove("seconds");
    }
    v
}

#[test]
fn the_bundled_search_ranks_and_its_shards_merge_into_the_same_result() {
    let (code, out, err) = run(&["search", "networks/search.mnet"]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(out.contains("search best_strut: vehicle `car`, 65 networks, 20 candidates"), "{out}");
    assert!(out.contains("    1. J1 = "), "{out}");

    let dir = std::env::temp_dir().join(format!("mechnet-search-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (_, whole, _) = run(&["search", "networks/search.mnet", "--json", "--threads", "1"]);
    let mut files = Vec::new();
    for i in 1..=3 {
        let (code, shard, err) = run(&["search", "networks/search.mnet", "--json", "--shard", &format!("{i}/3")]);
        assert_eq!(code, Some(0), "{err}");
        let path = dir.join(format!("{i}.json"));
        std::fs::write(&path, shard).unwrap();
        files.push(path.display().to_string());
    }
    let csv = dir.join("ranking.csv");
    let mut args = vec!["merge", "--json", "--csv", csv.to_str().unwrap()];
    args.extend(files.iter().map(String::as_str));
    let (code, merged, err) = run(&args);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(without_seconds(&merged), without_seconds(&whole));
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert!(rows.starts_with("search,rank,objective,value,improvement_percent,constraints,network\n"), "{rows}");
    assert_eq!(rows.lines().count(), 1 + 10, "{rows}");

    // A shard missing is bad input, exit 2.
    let (code, _, err) = run(&["merge", &files[0], &files[1]]);
    assert_eq!(code, Some(2));
    assert!(err.contains("merge needs each of 1/N"), "{err}");
    let (code, _, err) = run(&["search", "networks/search.mnet", "--shard", "4/3"]);
    assert_eq!(code, Some(2), "{err}");

    // The last shard of a search with a changed constraint is another search's: refused.
    let text = std::fs::read_to_string(root().join("networks/search.mnet")).unwrap();
    let changed = dir.join("changed.mnet");
    std::fs::write(&changed, text.replace("J3 <= 1.0 * J3(car)", "J3 <= 0.99 * J3(car)")).unwrap();
    let (code, other, err) = run(&["search", changed.to_str().unwrap(), "--json", "--shard", "3/3"]);
    assert_eq!(code, Some(0), "{err}");
    let other_path = dir.join("other.json");
    std::fs::write(&other_path, other).unwrap();
    let (code, _, err) = run(&["merge", &files[0], &files[1], other_path.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("search `best_strut` differs between the results"), "{err}");
}

#[test]
fn a_search_without_a_feasible_candidate_exits_1() {
    let dir = std::env::temp_dir().join(format!("mechnet-search-none-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("none.mnet");
    let text = std::fs::read_to_string(root().join("networks/search.mnet"))
        .unwrap()
        .replace("subject_to = J3 <= 1.0 * J3(car)", "subject_to = J3 <= 0.1 * J3(car)");
    std::fs::write(&file, text).unwrap();
    let (code, out, err) = run(&["search", file.to_str().unwrap()]);
    assert_eq!(code, Some(1), "{out}{err}");
    assert!(out.contains("no candidate meets every constraint"), "{out}");
}

#[test]
fn sweeps_and_searches_plot_as_svg() {
    let dir = std::env::temp_dir().join(format!("mechnet-plots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let heat = dir.join("sweep.svg");
    let (code, _, err) = run(&["sweep", "networks/sweep.mnet", "--plot", heat.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    let svg = std::fs::read_to_string(&heat).unwrap();
    // A heat map per measure: 4 measures × 25 cells, and the four captions.
    assert!(svg.matches("<rect").count() >= 100, "{}", svg.matches("<rect").count());
    assert!(svg.contains("J1 of new (sweep k_and_b)") && svg.contains("J3 of new"), "captions");
    let front = dir.join("pareto.svg");
    let (code, _, err) = run(&["search", "networks/search.mnet", "--plot", front.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(std::fs::read_to_string(&front).unwrap().contains("search best_strut: J1 against J3"));
    // A sweep of three parameters on a grid cannot be drawn: bad input, with the reason.
    let three = dir.join("three.mnet");
    let text = std::fs::read_to_string(root().join("networks/sweep.mnet"))
        .unwrap()
        .replace("param b = 20 kg", "param m = 63 kg\nparam b = 20 kg")
        .replace("sprung_mass    = 63 kg", "sprung_mass    = m")
        .replace("b 0 kg .. 40 kg in 5", "b 0 kg .. 40 kg in 5, m 60 kg .. 66 kg in 2");
    std::fs::write(&three, text).unwrap();
    let (code, _, err) = run(&["sweep", three.to_str().unwrap(), "--plot", dir.join("x.svg").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("one varied parameter, or two on a grid"), "{err}");
}

/// A constraint a search reports as met is met as a `check` evaluates it: every ranked
/// network, put in the car, passes `J3 <= 1.0 * J3(car)` (ranks at the limit once broke it by
/// the optimiser's tolerance, and such a check failed).
#[test]
fn every_ranked_candidate_passes_a_check_of_the_searchs_constraint() {
    let (code, json, err) = run(&["search", "networks/search.mnet", "--json"]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let ranking = v["searches"][0]["ranking"].as_array().unwrap();
    let mut src = String::from("import \"search.mnet\"\n");
    let mut assertions = String::new();
    for r in ranking {
        let (i, network) = (r["rank"].as_u64().unwrap(), r["network"].as_str().unwrap());
        src.push_str(&format!("network n{i} = {network}\nvehicle c{i} = car {{ strut = n{i} }}\n"));
        assertions.push_str(&format!("  J3(c{i}, speed = 25 m/s) <= 1.0 * J3(car, speed = 25 m/s)\n"));
    }
    src.push_str(&format!("check ranked {{\n{assertions}}}\n"));
    let dir = std::env::temp_dir().join(format!("mechnet-ranked-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("mechnet.toml"), "").unwrap();
    std::fs::copy(root().join("networks/search.mnet"), dir.join("search.mnet")).unwrap();
    std::fs::write(dir.join("ranked.mnet"), src).unwrap();
    let (code, out, err) = run(&["check", dir.join("ranked.mnet").to_str().unwrap()]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert_eq!(ranking.len(), 10);
    std::fs::remove_dir_all(&dir).unwrap();
}
