//! A pull request nobody has read: inputs stay inside the project and are never echoed when
//! they are not `.mnet` text, outputs never destroy inputs or special files, names cannot
//! inject lines into logs, and each check runs once.

mod common;

use std::path::{Path, PathBuf};

use common::{mechnet, root};

/// What a secret outside the project holds; no output may ever contain it.
const SECRET: &str = "hunter2-0123456789";

/// A scratch folder holding `project/` (marked by `.git`, with these files) and `outside/`
/// (a secret, and a valid `.mnet` file), both fresh.
fn workspace(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("untrusted-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("project/.git")).unwrap();
    std::fs::create_dir_all(dir.join("outside")).unwrap();
    std::fs::write(dir.join("project/.git/config"), format!("[http]\n  extraheader = AUTHORIZATION: basic {SECRET}\n"))
        .unwrap();
    std::fs::write(dir.join("outside/secret.txt"), format!("TOKEN={SECRET}\n")).unwrap();
    std::fs::write(dir.join("outside/valid.mnet"), "network outer = spring(1 kN/m)\n").unwrap();
    for (path, text) in files {
        let p = dir.join("project").join(path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    dir
}

/// Exit code, standard output and standard error of `mechnet ARGS` run in `dir`.
fn run_in(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    outcome(mechnet().current_dir(dir).args(args).output().unwrap())
}

fn outcome(out: std::process::Output) -> (Option<i32>, String, String) {
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.code(), text(&out.stdout), text(&out.stderr))
}

fn assert_refused(dir: &Path, file: &str, why: &str) {
    for args in [
        vec!["compile", file],
        vec!["compile", file, "--json"],
        vec!["check", file, "--format", "github", "--junit", "report.xml"],
    ] {
        let (code, out, err) = run_in(&dir.join("project"), &args);
        assert_eq!(code, Some(2), "{args:?}: {out}{err}");
        assert!(err.contains(why), "{args:?}: {err}");
        let report = std::fs::read_to_string(dir.join("project/report.xml")).unwrap_or_default();
        for text in [&out, &err, &report] {
            assert!(!text.contains(SECRET) && !text.contains("TOKEN"), "{args:?} echoed the secret: {text}");
        }
    }
}

#[test]
fn imports_and_tables_outside_the_root_are_refused_by_path() {
    let dir = workspace(
        "outside",
        &[
            ("absolute.mnet", &format!("import \"{}\"\n", root().join("networks/car.mnet").display())),
            ("parent.mnet", "import \"../outside/valid.mnet\"\n"),
            ("secret.mnet", "import \"../outside/secret.txt\"\n"),
            ("table.mnet", "road r = table(\"../outside/secret.txt\")\n"),
            ("sub/deep.mnet", "import \"../../outside/valid.mnet\"\n"),
            ("links.mnet", "import \"link.mnet\"\n"),
        ],
    );
    std::os::unix::fs::symlink(dir.join("outside/valid.mnet"), dir.join("project/link.mnet")).unwrap();
    for file in ["absolute.mnet", "parent.mnet", "secret.mnet", "table.mnet", "sub/deep.mnet", "links.mnet"] {
        assert_refused(&dir, file, "outside the project root");
    }
    // A symbolic link committed in place of a file is resolved before the check.
    std::os::unix::fs::symlink(dir.join("outside/secret.txt"), dir.join("project/evil.mnet")).unwrap();
    assert_refused(&dir, "evil.mnet", "outside the project root");
    let (code, out, err) = run_in(&dir.join("project"), &["check", ".", "--format", "github"]);
    assert_eq!(code, Some(2));
    assert!(!out.contains(SECRET) && !err.contains(SECRET), "{out}{err}");
    // A folder given to `check` that is a link out of the project is not a way out.
    std::os::unix::fs::symlink(dir.join("outside"), dir.join("project/linked")).unwrap();
    let (code, out, err) = run_in(&dir.join("project"), &["check", "linked"]);
    assert_eq!(code, Some(2), "{out}{err}");
    assert!(err.contains("outside the project root"), "{err}");
    // Without a marked root, the current folder `/` is no root: the file's folder is.
    let loose = std::env::temp_dir().join(format!("mechnet-loose-{}", std::process::id()));
    std::fs::create_dir_all(&loose).unwrap();
    let file = loose.join("a.mnet");
    std::fs::write(&file, format!("import \"{}\"\n", dir.join("outside/valid.mnet").display())).unwrap();
    let (code, _, err) = run_in(Path::new("/"), &["compile", file.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("outside the project root"), "{err}");
    std::fs::remove_dir_all(&loose).unwrap();
    // `--root` widens the root deliberately.
    let (code, out, err) = run_in(&dir.join("project"), &["compile", "parent.mnet", "--root", ".."]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(out.contains("outer"), "{out}");
}

#[test]
fn files_that_are_not_mnet_text_are_located_never_quoted() {
    let dir = workspace(
        "not-mnet",
        &[
            (".env", &format!("GITHUB_TOKEN={SECRET}\nOTHER=1\n")),
            ("env.mnet", "network a = spring(1 kN/m)\nimport \".env\"\n"),
            ("git.mnet", "import \".git/config\"\n"),
            ("nul.mnet", "import \"blob.bin\"\n"),
            ("table.mnet", "road r = table(\".env\")\n"),
            ("late.csv", &format!("t,z\n0,0\n1,{SECRET}{SECRET}\n")),
            ("late.mnet", "road r = table(\"late.csv\")\n"),
        ],
    );
    std::fs::write(dir.join("project/blob.bin"), format!("param\0{SECRET}").as_bytes()).unwrap();
    assert_refused(
        &dir,
        "env.mnet",
        "`.env` is not .mnet text: it is not a .mnet file, and does not parse at line 1, column 1",
    );
    assert_refused(&dir, "git.mnet", "inside a .git folder");
    assert_refused(&dir, "nul.mnet", "`blob.bin` is not .mnet text: a NUL byte at line 1, column 6");
    assert_refused(&dir, "table.mnet", "this is not a table (its text is not shown)");
    // A bad row after good ones is quoted, cut short.
    let (code, _, err) = run_in(&dir.join("project"), &["compile", "late.mnet"]);
    assert_eq!(code, Some(2));
    let quoted = format!("found `1,{}…`", &format!("{SECRET}{SECRET}")[..22]);
    assert!(err.contains(&quoted) && !err.contains(&format!("{SECRET}{SECRET}")), "{err}");
    // A `.mnet` file's typo, even in its first word, is an ordinary error, shown with its caret.
    std::fs::write(dir.join("project/typo.mnet"), "netwrk y = spring(1 kN/m) | dampr(3)\n").unwrap();
    let (code, _, err) = run_in(&dir.join("project"), &["compile", "typo.mnet"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("netwrk") && err.contains("typo.mnet:1:1"), "{err}");
    // A file that is not `.mnet` is judged by what it is, not by the name of a link to it; one
    // whose first line happens to begin a declaration is refused too.
    std::fs::write(dir.join("project/config.py"), format!("import os\nTOKEN = \"{SECRET}\"\n")).unwrap();
    std::os::unix::fs::symlink("config.py", dir.join("project/config.mnet")).unwrap();
    std::fs::write(dir.join("project/py.mnet"), "import \"config.mnet\"\n").unwrap();
    assert_refused(
        &dir,
        "py.mnet",
        "is not .mnet text: it is not a .mnet file, and does not parse at line 1, column 8",
    );
    // A byte-order mark changes nothing.
    std::fs::write(dir.join("project/bom.env"), format!("\u{feff}GITHUB_TOKEN={SECRET}\n")).unwrap();
    std::fs::write(dir.join("project/bom.mnet"), "import \"bom.env\"\n").unwrap();
    assert_refused(&dir, "bom.mnet", "is not .mnet text");
}

#[test]
fn one_file_under_two_spellings_is_read_once() {
    let dir = workspace(
        "spellings",
        &[
            ("lib/struts.mnet", "network soft = spring(10 kN/m)\n"),
            ("a.mnet", "import \"lib/struts.mnet\"\nimport \"alias.mnet\"\nimport \"linked/struts.mnet\"\n"),
        ],
    );
    let project = dir.join("project");
    std::os::unix::fs::symlink(project.join("lib/struts.mnet"), project.join("alias.mnet")).unwrap();
    std::os::unix::fs::symlink(project.join("lib"), project.join("linked")).unwrap();
    let absolute = project.join("a.mnet");
    for file in ["a.mnet", absolute.to_str().unwrap()] {
        let (code, out, err) = run_in(&project, &["compile", file]);
        assert_eq!(code, Some(0), "{out}{err}");
        assert!(out.contains("soft:"), "{out}");
    }
}

#[test]
fn outputs_never_replace_an_input_of_the_run() {
    let car = std::fs::read_to_string(root().join("networks/car.mnet")).unwrap();
    let kerb = std::fs::read_to_string(root().join("networks/kerb.csv")).unwrap();
    let dir = workspace(
        "outputs",
        &[
            ("car.mnet", &car),
            ("kerb.csv", &kerb),
            ("s.mnet", "import \"car.mnet\"\ncheck c {\n  stable(fsae_quarter)\n}\n"),
            (
                "sweep.mnet",
                "import \"car.mnet\"\nroad kerb = table(\"kerb.csv\")\n\
                 sweep s {\n  vehicle = fsae_quarter\n  vary = k 20 kN/m .. 28 kN/m in 2\n  measure = J1, peak(zs, kerb)\n}\n",
            ),
            (
                "search.mnet",
                "import \"car.mnet\"\nsearch s {\n  vehicle = fsae_quarter\n  elements = spring <= 1, damper <= 1, total <= 2\n\
                 values = spring 10 kN/m .. 40 kN/m, damper 300 N*s/m .. 3 kN*s/m\n  minimize = J1\n  speed = 20 m/s\n}\n",
            ),
        ],
    );
    let project = dir.join("project");
    for (args, victim, contents) in [
        (vec!["check", "s.mnet", "--junit", "car.mnet"], "car.mnet", &car),
        (vec!["check", "s.mnet", "--junit", "./sub/../car.mnet"], "car.mnet", &car),
        (vec!["sweep", "sweep.mnet", "--csv", "kerb.csv"], "kerb.csv", &kerb),
        (vec!["search", "search.mnet", "--csv", "car.mnet"], "car.mnet", &car),
    ] {
        std::fs::create_dir_all(project.join("sub")).unwrap();
        let (code, out, err) = run_in(&project, &args);
        assert_eq!(code, Some(2), "{args:?}: {out}{err}");
        assert!(err.contains("is an input of this run"), "{args:?}: {err}");
        assert_eq!(&std::fs::read_to_string(project.join(victim)).unwrap(), contents, "{args:?}");
    }
}

#[test]
fn devices_fifos_and_links_are_written_in_place() {
    let dir = workspace(
        "special",
        &[("s.mnet", "network a = spring(1 kN/m)\ncheck c {\n  static_stiffness(a) == 1 kN/m ± 1 %\n}\n")],
    );
    let project = dir.join("project");
    // A FIFO (or a device) given by name is written into, not replaced.
    let fifo = dir.join("outside/pipe.xml");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let (code, out, err) = run_in(&project, &["check", "s.mnet", "--junit", fifo.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(reader.join().unwrap().contains("<testsuites"));
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    // A link committed in the project is not followed out of it, to a device or a file.
    std::os::unix::fs::symlink("/dev/null", project.join("null.xml")).unwrap();
    std::fs::write(dir.join("outside/victim"), "precious").unwrap();
    std::os::unix::fs::symlink(dir.join("outside/victim"), project.join("report.xml")).unwrap();
    for link in ["null.xml", "report.xml"] {
        let (code, _, err) = run_in(&project, &["check", "s.mnet", "--junit", link]);
        assert_eq!(code, Some(2), "{link}: {err}");
        assert!(
            err.contains("a symbolic link inside the project") && err.contains("outside the project root"),
            "{err}"
        );
        assert!(std::fs::symlink_metadata(project.join(link)).unwrap().file_type().is_symlink());
    }
    assert_eq!(std::fs::read_to_string(dir.join("outside/victim")).unwrap(), "precious");
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
    // A link to a regular file keeps pointing at it; the file is replaced.
    std::fs::write(project.join("real.xml"), "old").unwrap();
    std::os::unix::fs::symlink("real.xml", project.join("alias.xml")).unwrap();
    let (code, ..) = run_in(&project, &["check", "s.mnet", "--junit", "alias.xml"]);
    assert_eq!(code, Some(0));
    assert!(std::fs::symlink_metadata(project.join("alias.xml")).unwrap().file_type().is_symlink());
    assert!(std::fs::read_to_string(project.join("real.xml")).unwrap().contains("<testsuites"));
    // A new report is readable by others, as files a tool writes are (rw-r--r--).
    use std::os::unix::fs::PermissionsExt;
    let (code, ..) = run_in(&project, &["check", "s.mnet", "--junit", "new.xml"]);
    assert_eq!(code, Some(0));
    assert_eq!(std::fs::metadata(project.join("new.xml")).unwrap().permissions().mode() & 0o777, 0o644);
    // `-` is standard output.
    let (code, out, _) = run_in(&project, &["check", "s.mnet", "--junit", "-"]);
    assert_eq!(code, Some(0));
    assert!(out.contains("<testsuites") && out.contains("1 passed, 0 failed"), "{out}");
    // No temporary file is left behind.
    let left: Vec<_> = std::fs::read_dir(&project)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn names_cannot_start_a_line_of_a_log_or_drive_a_terminal() {
    let name = "x\n::warning title=pwn::injected\n\u{1b}[31m.mnet";
    let dir = workspace("names", &[]);
    let project = dir.join("project");
    std::fs::write(
        project.join(name),
        "network a = spring(1 kN/m)\ncheck c {\n  static_stiffness(a) == 2 kN/m ± 1 %\n}\n",
    )
    .unwrap();
    std::fs::write(project.join("broken\n::error::x.mnet"), "network a = spring(1 kN/m) | dampr(3)\n").unwrap();
    for args in
        [vec!["check", "."], vec!["check", ".", "--format", "github"], vec!["check", name, "--format", "github"]]
    {
        let (_, out, err) = run_in(&project, &args);
        for line in out.lines().chain(err.lines()) {
            assert!(!line.starts_with("::warning") && !line.starts_with("::error::x"), "{args:?}: {line:?}");
            assert!(!line.contains('\u{1b}'), "{args:?}: {line:?}");
        }
        assert!(out.contains("\\u{a}") || err.contains("\\u{a}"), "{args:?}: the name is shown escaped: {out}{err}");
    }
}

#[test]
fn each_check_runs_once_in_the_file_that_declares_it() {
    let dir = workspace(
        "once",
        &[
            ("b.mnet", "network nb = spring(1 kN/m)\ncheck in_b {\n  static_stiffness(nb) == 2 kN/m ± 1 %\n}\n"),
            ("a.mnet", "import \"b.mnet\"\ncheck in_a {\n  static_stiffness(nb) == 1 kN/m ± 1 %\n}\n"),
        ],
    );
    let project = dir.join("project");
    for args in [
        vec!["check", "a.mnet", "b.mnet", "--json"],
        vec!["check", "a.mnet", "--json"],
        vec!["check", "a.mnet", "./b.mnet", "b.mnet", "--json"],
    ] {
        let (code, out, err) = run_in(&project, &args);
        assert_eq!(code, Some(1), "{args:?}: {out}{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!((v["passed"].as_u64(), v["failed"].as_u64()), (Some(1), Some(1)), "{args:?}: {out}");
        let files = v["files"].as_array().unwrap();
        let owner: Vec<(&str, &str)> = files
            .iter()
            .flat_map(|f| {
                f["checks"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(move |c| (f["path"].as_str().unwrap(), c["name"].as_str().unwrap()))
            })
            .collect();
        assert_eq!(owner.len(), 2, "{args:?}: {owner:?}");
        assert!(owner.iter().any(|(p, c)| p.ends_with("a.mnet") && *c == "in_a"), "{owner:?}");
        assert!(owner.iter().any(|(p, c)| p.ends_with("b.mnet") && *c == "in_b"), "{owner:?}");
    }
}

#[test]
fn imports_of_fifos_are_refused_at_once() {
    let dir = workspace("fifos", &[]);
    let project = dir.join("project");
    let mut text = String::new();
    for i in 0..6 {
        assert!(
            std::process::Command::new("mkfifo").arg(project.join(format!("f{i}.mnet"))).status().unwrap().success()
        );
        text.push_str(&format!("import \"f{i}.mnet\"\n"));
    }
    std::fs::write(project.join("a.mnet"), text).unwrap();
    let out = mechnet()
        .current_dir(&project)
        .args(["compile", "a.mnet"])
        .timeout(std::time::Duration::from_secs(60))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.matches("not a regular file").count(), 6, "{err}");
}

/// `mechnet ARGS` in `dir`, ended (and failed) if it runs past a minute: these inputs once took
/// minutes, and now take well under a second.
fn run_bounded(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    outcome(mechnet().current_dir(dir).args(args).timeout(std::time::Duration::from_secs(60)).output().unwrap())
}

#[test]
fn cost_grows_with_the_input_not_faster() {
    let car = std::fs::read_to_string(root().join("networks/car.mnet")).unwrap();
    let mut chain = format!("{car}vehicle v0 = fsae_quarter {{ }}\n");
    chain.extend((1..20_000).map(|i| format!("vehicle v{i} = v{} {{ }}\n", i - 1)));
    let mut cycle = car.clone();
    cycle.extend((0..4000).map(|i| format!("vehicle w{i} = w{} {{ }}\n", (i + 1) % 4000)));
    let assertions: String = (0..50_000).map(|_| "  static_stiffness(base) == 24 kN/m ± 1 %\n").collect();
    let dir = workspace(
        "cost",
        &[
            ("chain.mnet", &chain),
            ("cycle.mnet", &cycle),
            ("many.mnet", &format!("{car}check many {{\n{assertions}}}\n")),
        ],
    );
    let project = dir.join("project");
    // A chain of 20 000 derived vehicles (a 1 MB file) once took over a minute.
    let (code, out, err) = run_bounded(&project, &["list", "chain.mnet"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("v19999"), "{out}");
    // A cycle of 4 000 is one diagnostic, naming the cycle by its ends.
    let (code, _, err) = run_bounded(&project, &["list", "cycle.mnet"]);
    assert_eq!(code, Some(2));
    assert_eq!(err.matches("error[reference-cycle]").count(), 1, "{err}");
    assert!(err.contains("w0 → w1 → w2 → w3 → w4 → … 3991 more … → w3996"), "{err}");
    // 50 000 assertions in one check once took 22 s.
    let (code, out, err) = run_bounded(&project, &["check", "many.mnet"]);
    assert_eq!(code, Some(0), "{out}{err}");
    // A thread count nobody can start is clamped.
    let (code, _, err) = run_bounded(&root(), &["sweep", "networks/sweep.mnet", "--threads", "99999999999"]);
    assert_eq!(code, Some(0), "{err}");
}

#[test]
fn a_program_reads_a_path_once_and_at_most_256_paths() {
    let many: String = "import \"b.mnet\"\n".repeat(60_000);
    // `d` and `e` link to `.`: every `d/…/e/b.mnet` is another path to one file (with fewer
    // links than the system follows).
    let path = |n: usize, file: &str| format!("{}{}{file}", "d/".repeat(n % 20), "e/".repeat(n / 20));
    let spellings: String = (1..300).map(|n| format!("import \"{}\"\n", path(n, "b.mnet"))).collect();
    let tables: String = (0..300).map(|n| format!("road r{n} = table(\"{}\")\n", path(n, "t.csv"))).collect();
    let dir = workspace(
        "reads",
        &[
            ("b.mnet", "network b = spring(1 kN/m)\n"),
            ("t.csv", "0,0\n1,0\n"),
            ("many.mnet", &many),
            ("spellings.mnet", &spellings),
            ("tables.mnet", &tables),
        ],
    );
    let project = dir.join("project");
    std::os::unix::fs::symlink(".", project.join("d")).unwrap();
    std::os::unix::fs::symlink(".", project.join("e")).unwrap();
    let (code, out, err) = run_bounded(&project, &["compile", "many.mnet"]);
    assert_eq!(code, Some(0), "{out}{err}");
    for file in ["spellings.mnet", "tables.mnet"] {
        let (code, _, err) = run_bounded(&project, &["compile", file]);
        assert_eq!(code, Some(2), "{err}");
        assert!(err.contains("a program reads at most 256 files") && !err.contains("symbolic links"), "{file}: {err}");
    }
}

#[test]
fn a_vehicle_derived_from_a_broken_one_leaves_the_error_at_the_base() {
    let dir = workspace(
        "derived",
        &[(
            "a.mnet",
            "network n = spring(1 kN/m)\nvehicle c = b { strut = n }\n\
             vehicle b = quarter_cr {\n  sprung_mass = 63 kg\n  unsprung_mass = 12 kg\n  tyre_stiffness = 70 kN/m\n  strut = n\n}\n",
        )],
    );
    let (code, _, err) = run_in(&dir.join("project"), &["compile", "a.mnet"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("no vehicle model named `quarter_cr`"), "{err}");
}

#[test]
fn the_files_of_a_program_share_one_size_budget() {
    // Two files of 9 MiB (comments, cheap to parse): together past the 16 MiB a program reads.
    let line = format!("#{}\n", "x".repeat(1000));
    let big: String = line.repeat(9 * 1024 * 1024 / line.len());
    let dir = workspace(
        "budget",
        &[("a.mnet", "import \"one.mnet\"\nimport \"two.mnet\"\n"), ("one.mnet", &big), ("two.mnet", &big)],
    );
    let (code, _, err) = run_bounded(&dir.join("project"), &["compile", "a.mnet"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("error[limit]") && err.contains("at most 16777216 bytes together"), "{err}");
    assert!(err.contains("a.mnet:2:1"), "located at the import that passes it: {err}");
}
