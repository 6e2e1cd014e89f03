//! State-space models as MATLAB/Octave scripts.

use std::fmt::Write as _;

use mechnet_vehicle::StateSpace;

/// A script that builds `name`'s model as `sys = ss(A, B, C, D)` with its state, input and
/// output names (Octave needs its `control` package for `ss`; the matrices stand alone). A
/// model whose outputs depend on an input's rate (tyre damping with an inerter: D₁ ≠ 0) has
/// that matrix as `D1` beside it, which `ss` cannot hold; the script says so.
pub fn state_space_script(name: &str, model: &str, ss: &StateSpace) -> String {
    let mut out = format!("% mechnet: vehicle `{name}` ({model}), its minimal state-space model\n");
    let matrix = |out: &mut String, label: &str, m: &mechnet_vehicle::Matrix| {
        let _ = write!(out, "{label} = [");
        for i in 0..m.nrows() {
            if i > 0 {
                out.push_str(";\n     ");
            }
            let row: Vec<String> = (0..m.ncols()).map(|j| format!("{:e}", m[(i, j)])).collect();
            out.push_str(&row.join(", "));
        }
        if m.nrows() == 0 || m.ncols() == 0 {
            let _ = write!(out, "zeros({}, {})", m.nrows(), m.ncols());
        }
        out.push_str("];\n");
    };
    matrix(&mut out, "A", &ss.a);
    matrix(&mut out, "B", &ss.b);
    matrix(&mut out, "C", &ss.c);
    matrix(&mut out, "D", &ss.d);
    let names = |v: &[String]| v.iter().map(|s| format!("'{s}'")).collect::<Vec<_>>().join(", ");
    let _ = writeln!(out, "state_names = {{{}}};", names(&ss.states));
    let _ = writeln!(out, "input_names = {{{}}};", names(&ss.inputs));
    let _ = writeln!(out, "output_names = {{{}}};", names(&ss.outputs));
    if ss.d_dot.iter().any(|x| *x != 0.0) {
        matrix(&mut out, "D1", &ss.d_dot);
        out.push_str("% y also has D1 * du/dt (tyre damping with an inerter), which ss() cannot hold.\n");
    }
    out.push_str(
        "if exist('OCTAVE_VERSION', 'builtin')\n  pkg load control\nend\n\
         sys = ss(A, B, C, D, 'StateName', state_names, 'InputName', input_names, 'OutputName', output_names);\n",
    );
    out
}
