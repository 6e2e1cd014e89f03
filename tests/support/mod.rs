//! Independent ways to compute an admittance, for checking the reduction against.
#![allow(dead_code)]

use std::collections::HashMap;

use mechnet::SymbolicAdmittance;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// An element's admittance at `s`: k/s, c or b·s.
pub fn element(kind: &str, value: f64, s: Complex64) -> Complex64 {
    match kind {
        "spring" => value / s,
        "damper" => Complex64::new(value, 0.0),
        "inerter" => s * value,
        other => panic!("unknown element {other}"),
    }
}

/// The admittance between `top` and `bottom` of a netlist, by solving the nodal equations
/// Y·v = i directly in complex arithmetic (LU), with `bottom` grounded and a unit current
/// injected at `top`: Q = 1 / v_top.
pub fn nodal_admittance(nodes: usize, top: usize, bottom: usize, branches: &[(usize, usize, Complex64)]) -> Complex64 {
    let mut y = DMatrix::<Complex64>::zeros(nodes, nodes);
    for &(a, b, w) in branches {
        y[(a, a)] += w;
        y[(b, b)] += w;
        y[(a, b)] -= w;
        y[(b, a)] -= w;
    }
    let keep: Vec<usize> = (0..nodes).filter(|&n| n != bottom).collect();
    let reduced = DMatrix::from_fn(keep.len(), keep.len(), |i, j| y[(keep[i], keep[j])]);
    let mut current = DVector::<Complex64>::zeros(keep.len());
    let t = keep.iter().position(|&n| n == top).unwrap();
    current[t] = Complex64::new(1.0, 0.0);
    let v = reduced.lu().solve(&current).expect("the nodal matrix of a connected network is regular");
    Complex64::new(1.0, 0.0) / v[t]
}

/// The files a source names (logged roads), read from networks/ where the examples are; a
/// name that is not there is left out.
pub fn files_for(src: &str) -> mechnet::Files {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("networks");
    let mut files = mechnet::Files::new();
    for (path, _) in mechnet::file_references(src) {
        if let Ok(text) = std::fs::read_to_string(dir.join(&path)) {
            files.insert(path, text);
        }
    }
    files
}

/// Evaluates a symbolic admittance at parameter values and `s`, in f64.
pub fn eval_symbolic(sym: &SymbolicAdmittance, values: &HashMap<&str, f64>, s: Complex64) -> Complex64 {
    let eval = |p: &mechnet::stages::algebra::MPoly| {
        p.terms()
            .iter()
            .map(|(m, c)| {
                let mut t = Complex64::new(c.to_string().parse::<f64>().unwrap(), 0.0);
                t *= s.powu(m.s_power() as u32);
                for (i, name) in sym.symbols.iter().enumerate() {
                    t *= values[name.as_str()].powi(m.0[i + 1] as i32);
                }
                t
            })
            .sum::<Complex64>()
    };
    eval(&sym.function.num) / eval(&sym.function.den)
}

/// Relative difference, scaled by the larger magnitude.
pub fn rel_err(a: Complex64, b: Complex64) -> f64 {
    (a - b).norm() / a.norm().max(b.norm()).max(f64::MIN_POSITIVE)
}

/// Compiles source that must be valid.
pub fn compile(src: &str) -> mechnet::Module {
    let files = files_for(src);
    match mechnet::compile(src, &mechnet::CompileOptions { files, ..Default::default() }) {
        Ok(m) => m,
        Err(d) => panic!("{}\n{}", mechnet::render_diagnostics(&d, "test.mnet", src), src),
    }
}

/// An `n × n` grid netlist between opposite corners, `element(i)` on its `i`-th edge (row by
/// row, the right edge before the lower one): not series-parallel for n ≥ 3.
pub fn grid_netlist(n: usize, element: impl Fn(usize) -> String) -> String {
    let mut src = format!("network grid {{\n  terminals n0_0, n{0}_{0}\n", n - 1);
    let mut i = 0;
    for r in 0..n {
        for c in 0..n {
            for (rr, cc) in [(r, c + 1), (r + 1, c)] {
                if rr < n && cc < n {
                    src.push_str(&format!("  {} n{r}_{c} n{rr}_{cc}\n", element(i)));
                    i += 1;
                }
            }
        }
    }
    src + "}\n"
}
