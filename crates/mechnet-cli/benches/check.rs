//! `mechnet check` as a whole process: a file of 20 checks over quarter cars (each a strut of
//! its own, verdicts, J1 against the base car's, a simulated peak, a band peak).

use std::path::PathBuf;
use std::process::Command;

fn main() {
    divan::main();
}

/// A file of 20 checks over 20 quarter cars, written once into the temporary folder.
fn twenty_checks() -> PathBuf {
    let car = include_str!("../../../networks/car.mnet");
    let mut src = String::from("import \"car.mnet\"\n");
    for i in 0..20 {
        let b = 5 + i;
        src.push_str(&format!(
            "network s{i} = spring(k) | damper(c) | inerter({b} kg)\nvehicle q{i} = fsae_quarter {{ strut = s{i} }}\n\
             check c{i} {{\n  positive_real(s{i})\n  stable(q{i})\n  static_stiffness(s{i}) == 24 kN/m ± 1 %\n  \
             J1(q{i}) <= 1.5 * J1(fsae_quarter)\n  peak(q{i}, zs, hump) <= 0.05 m\n  \
             band_peak(q{i}, zr:zs_acc, 1 Hz .. 4 Hz) <= band_peak(fsae_quarter, zr:zs_acc, 1 Hz .. 4 Hz)\n}}\n"
        ));
    }
    let dir = std::env::temp_dir().join(format!("mechnet-bench-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("car.mnet"), car).unwrap();
    std::fs::write(dir.join("twenty.mnet"), src).unwrap();
    dir.join("twenty.mnet")
}

#[divan::bench(sample_count = 20)]
fn twenty_quarter_car_checks(bencher: divan::Bencher) {
    let file = twenty_checks();
    bencher.bench(|| {
        let out = Command::new(env!("CARGO_BIN_EXE_mechnet")).arg("check").arg(&file).output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stdout));
    });
}
