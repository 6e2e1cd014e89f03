//! `mechnet fmt` never changes meaning: every bundled file and the fuzz seeds, formatted,
//! compile to the same exact admittance of every network and the same exact state space of
//! every vehicle; formatting again changes nothing; every comment survives, in order.

use std::path::{Path, PathBuf};

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(files(&path));
        } else if path.extension().is_some_and(|e| e == "mnet") {
            out.push(path);
        }
    }
    out.sort();
    out
}

/// Compiles `src` as the file at `path`, its imports and tables read beside it (their own
/// text, unformatted: only the root file changes).
fn compiled(path: &Path, src: &str) -> Result<mechnet::Module, Vec<mechnet::Diagnostic>> {
    let dir = path.parent().unwrap().to_owned();
    let root = mechnet::Loaded::new("<root>", src.to_owned());
    let program = mechnet::Program::load("<root>", root, &mut |p: &str| {
        std::fs::read_to_string(dir.join(p))
            .map(|text| mechnet::Loaded::new(p, text))
            .map_err(|e| mechnet::ReadError::Refused(e.to_string()))
    });
    mechnet::compile_program(&program, &mechnet::CompileOptions::default())
}

/// Each comment's text, in order (what follows a `#` outside a string, to the line's end).
fn comments(src: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in src.lines() {
        let mut in_string = false;
        for (i, c) in line.char_indices() {
            match c {
                '"' => in_string = !in_string,
                '#' if !in_string => {
                    out.push(line[i..].trim_end().to_owned());
                    break;
                }
                _ => {}
            }
        }
    }
    out
}

fn same_meaning(what: &str, path: &Path, before: &str, after: &str) {
    let (a, b) = (compiled(path, before), compiled(path, after));
    let (a, b) = match (a, b) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(x), Err(y)) => {
            // A file that does not compile fails alike, with the same diagnostics.
            let codes = |d: &[mechnet::Diagnostic]| d.iter().map(|d| (d.code, d.message.clone())).collect::<Vec<_>>();
            assert_eq!(codes(&x), codes(&y), "{what}");
            return;
        }
        (a, b) => panic!("{what}: compiles before {}, after {}", a.is_ok(), b.is_ok()),
    };
    assert_eq!(a.networks().len(), b.networks().len(), "{what}");
    for (x, y) in a.networks().iter().zip(b.networks()) {
        assert_eq!(x.network.name, y.network.name, "{what}");
        assert_eq!(x.reduction.admittance.exact, y.reduction.admittance.exact, "{what}: {}", x.network.name);
    }
    assert_eq!(a.vehicles().len(), b.vehicles().len(), "{what}");
    for (x, y) in a.vehicles().iter().zip(b.vehicles()) {
        assert_eq!(x.vehicle.name, y.vehicle.name, "{what}");
        let (p, q) = (x.exact_state_space(), y.exact_state_space());
        assert!(
            p.a == q.a && p.b == q.b && p.c == q.c && p.d == q.d && p.d_dot == q.d_dot,
            "{what}: {}",
            x.vehicle.name
        );
    }
    let names = |m: &mechnet::Module| {
        (
            m.parameters().iter().map(|p| (p.name.clone(), p.value.clone())).collect::<Vec<_>>(),
            m.studies().iter().map(|s| s.name.clone()).collect::<Vec<_>>(),
            m.searches().len(),
            m.sweeps().len(),
            m.checks().len(),
            m.roads().len(),
        )
    };
    assert_eq!(names(&a), names(&b), "{what}");
}

#[test]
fn formatting_keeps_every_bundled_file_s_meaning_and_comments_and_is_idempotent() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut paths = files(&root.join("networks"));
    paths.extend(files(&root.join("tests/in")));
    assert!(paths.len() > 40, "{}", paths.len());
    for path in paths {
        let what = path.strip_prefix(root).unwrap().display().to_string();
        let before = std::fs::read_to_string(&path).unwrap();
        let after = mechnet::stages::syntax::format(&before);
        assert_eq!(mechnet::stages::syntax::format(&after), after, "{what}: not idempotent");
        assert_eq!(comments(&before), comments(&after), "{what}: comments");
        same_meaning(&what, &path, &before, &after);
    }
}

/// The bundled files are formatted (CI runs `mechnet fmt --check networks` too).
#[test]
fn the_bundled_networks_are_formatted() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for path in files(&root.join("networks")) {
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(mechnet::stages::syntax::format(&text), text, "{}: run `mechnet fmt` on it", path.display());
    }
}

/// Half-typed text never panics the formatter: random lines of the language's characters
/// (quotes, comments, braces and operators unbalanced, non-ASCII letters) format to text that
/// formats to itself.
#[test]
fn formatting_half_typed_text_never_panics_and_is_idempotent() {
    use rand_core::{Rng, SeedableRng};
    let alphabet: Vec<char> = "ab k1_(){}|-=<>.,\"#±+*/^%0123456789 \tμé\n\r".chars().collect();
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
    for _ in 0..3000 {
        let len = (rng.next_u32() % 80) as usize;
        let text: String = (0..len).map(|_| alphabet[(rng.next_u32() as usize) % alphabet.len()]).collect();
        let once = mechnet::stages::syntax::format(&text);
        assert_eq!(mechnet::stages::syntax::format(&once), once, "{text:?}");
    }
}
