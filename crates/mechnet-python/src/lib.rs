//! The native half of the `mechnet` Python package: a thin layer over the `mechnet` crate.
//! Bad input raises `mechnet.CompileError` (with `.diagnostics`); nothing panics across the
//! boundary (a panic would be caught by pyo3 as `PanicException`, and mechnet's library does
//! not panic on input); long work runs with the GIL released.

use std::collections::HashMap;
use std::sync::Arc;

use mechnet::synthesis::Topology;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

create_exception!(mechnet, CompileError, PyException, "A file that does not compile; `.diagnostics` lists why.");

/// A compiled program: its module and the files it was read from (for diagnostics).
#[pyclass(frozen, module = "mechnet._native")]
struct Module {
    module: Arc<mechnet::Module>,
    sources: Arc<mechnet::Sources>,
}

fn diagnostics_error(py: Python<'_>, diagnostics: &[mechnet::Diagnostic], sources: &mechnet::Sources) -> PyErr {
    let list = PyList::empty(py);
    for d in diagnostics {
        let located = mechnet::LocatedDiagnostic::in_sources(d, sources);
        let item = PyDict::new(py);
        let _ = item.set_item("severity", located.severity);
        let _ = item.set_item("code", located.code);
        let _ = item.set_item("message", &located.message);
        let _ = item.set_item("file", located.file.as_deref());
        let _ = item.set_item("line", located.line);
        let _ = item.set_item("column", located.column);
        let _ = item.set_item("help", located.help.as_deref());
        let _ = item.set_item("rendered", mechnet::render_in(std::slice::from_ref(d), sources));
        let _ = list.append(item);
    }
    let first = diagnostics.first().map_or_else(|| "the file does not compile".to_owned(), |d| d.message.clone());
    let more = if diagnostics.len() > 1 { format!(" (and {} more)", diagnostics.len() - 1) } else { String::new() };
    let err = CompileError::new_err(format!("{first}{more}"));
    let _ = err.value(py).setattr("diagnostics", list);
    err
}

fn overrides(set: Option<HashMap<String, Bound<'_, PyAny>>>) -> PyResult<Vec<mechnet::Override>> {
    let mut out = Vec::new();
    for (name, value) in set.unwrap_or_default() {
        let value = match value.extract::<f64>() {
            Ok(x) => format!("{x:e}"),
            Err(_) => value
                .extract::<String>()
                .map_err(|_| PyValueError::new_err(format!("set[{name:?}]: a number or a string such as '25 kN/m'")))?,
        };
        out.push(mechnet::Override { name, value, spelling: mechnet::Spelling::Mapping });
    }
    out.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(out)
}

fn compile_program(py: Python<'_>, program: mechnet::Program, set: Vec<mechnet::Override>) -> PyResult<Module> {
    let options = mechnet::CompileOptions { overrides: set, ..Default::default() };
    let result = py.detach(|| mechnet::compile_program(&program, &options));
    match result {
        Ok(module) => Ok(Module { module: Arc::new(module), sources: Arc::new(program.sources) }),
        Err(d) => Err(diagnostics_error(py, &d, &program.sources)),
    }
}

/// Compiles `text`; `files` gives the text of every file it imports or names, by path.
#[pyfunction]
#[pyo3(signature = (text, files = None, set = None))]
fn compile(
    py: Python<'_>,
    text: &str,
    files: Option<HashMap<String, String>>,
    set: Option<HashMap<String, Bound<'_, PyAny>>>,
) -> PyResult<Module> {
    let files: mechnet::Files = files.unwrap_or_default().into_iter().collect();
    compile_program(py, mechnet::Program::from_text(text, &files), overrides(set)?)
}

/// Reads and compiles the file at `path`, with the files it imports and names.
#[pyfunction]
#[pyo3(signature = (path, set = None))]
fn load(py: Python<'_>, path: &str, set: Option<HashMap<String, Bound<'_, PyAny>>>) -> PyResult<Module> {
    // A file is known by its canonical path, so two spellings of it are one file.
    let read = |p: &str| -> Result<mechnet::Loaded, mechnet::ReadError> {
        let limit = mechnet::stages::syntax::limits::MAX_SOURCE_BYTES;
        if std::fs::metadata(p)?.len() > limit as u64 {
            return Err(mechnet::ReadError::TooLong { limit });
        }
        let identity = std::fs::canonicalize(p)?.display().to_string();
        mechnet::Loaded::from_bytes(identity, std::fs::read(p)?)
    };
    let root = read(path).map_err(|e| PyValueError::new_err(format!("cannot read {path}: {e}")))?;
    let program = mechnet::Program::load(path, root, &mut |p: &str| read(p));
    compile_program(py, program, overrides(set)?)
}

fn not_found(kind: &str, name: &str, names: Vec<String>) -> PyErr {
    PyKeyError::new_err(format!("no {kind} named {name:?}; the file has {}", names.join(", ")))
}

fn bad_request(d: mechnet::Diagnostic) -> PyErr {
    let help = d.help.map(|h| format!(" ({h})")).unwrap_or_default();
    PyValueError::new_err(format!("{}{help}", d.message))
}

impl Module {
    fn vehicle(&self, name: &str) -> PyResult<&mechnet::CompiledVehicle> {
        self.module.vehicle(name).ok_or_else(|| {
            not_found("vehicle", name, self.module.vehicles().iter().map(|v| v.vehicle.name.clone()).collect())
        })
    }

    fn network(&self, name: &str) -> PyResult<&mechnet::CompiledNetwork> {
        self.module.network(name).ok_or_else(|| {
            not_found("network", name, self.module.networks().iter().map(|n| n.network.name.clone()).collect())
        })
    }
}

#[pymethods]
impl Module {
    /// The networks' names, in the file's order.
    fn networks(&self) -> Vec<String> {
        self.module.networks().iter().map(|n| n.network.name.clone()).collect()
    }

    /// The vehicles' names.
    fn vehicles(&self) -> Vec<String> {
        self.module.vehicles().iter().map(|v| v.vehicle.name.clone()).collect()
    }

    /// (num, den, symbolic): Q(s)'s coefficients ascending in s, den monic, and its symbolic form.
    fn admittance(&self, network: &str) -> PyResult<(Vec<f64>, Vec<f64>, Option<String>)> {
        let n = self.network(network)?;
        let (num, den) = n.reduction.admittance.exact.coefficients_f64();
        let symbolic = n.reduction.admittance.symbolic.as_ref().and_then(|s| s.as_ref().ok()).map(|s| s.display());
        Ok((num, den, symbolic))
    }

    /// (positive_real, verdict in words), decided exactly.
    fn positive_real(&self, network: &str) -> PyResult<(bool, String)> {
        let v = mechnet::stages::eval::positive_real(&self.network(network)?.reduction.admittance.exact);
        Ok((v.positive_real, v.describe()))
    }

    /// (A, B, C, D, D₁, states, inputs, outputs) of a vehicle's minimal model, rows of lists;
    /// D₁ is the input-rate feedthrough (y = C x + D u + D₁ u̇).
    #[allow(clippy::type_complexity)]
    fn state_space(
        &self,
        vehicle: &str,
    ) -> PyResult<(
        Vec<Vec<f64>>,
        Vec<Vec<f64>>,
        Vec<Vec<f64>>,
        Vec<Vec<f64>>,
        Vec<Vec<f64>>,
        Vec<String>,
        Vec<String>,
        Vec<String>,
    )> {
        let r = mechnet::StateSpaceReport::new(&self.vehicle(vehicle)?.model);
        Ok((r.a, r.b, r.c, r.d, r.d_dot, r.states, r.inputs, r.outputs))
    }

    /// (re, im) of the response `input` → `output` at each frequency in `hz`.
    fn frequency_response(
        &self,
        py: Python<'_>,
        vehicle: &str,
        input: &str,
        output: &str,
        hz: Vec<f64>,
    ) -> PyResult<(Vec<f64>, Vec<f64>)> {
        let ss = &self.vehicle(vehicle)?.model;
        let u = ss.input(input).ok_or_else(|| not_found("input", input, ss.inputs.clone()))?;
        let y = ss.output(output).ok_or_else(|| not_found("output", output, ss.outputs.clone()))?;
        if let Some(f) = hz.iter().find(|f| !(f.is_finite() && **f >= 0.0)) {
            return Err(PyValueError::new_err(format!("frequency {f} Hz: give finite frequencies ≥ 0")));
        }
        let r = py.detach(|| mechnet::stages::eval::frequency_response(ss, u, y, &hz));
        let (re, im) = r
            .magnitude
            .iter()
            .zip(&r.phase_deg)
            .map(|(m, p)| (m * p.to_radians().cos(), m * p.to_radians().sin()))
            .unzip();
        Ok((re, im))
    }

    /// The certified poles as (re, im) pairs, and the exact stability verdict in words.
    fn poles(&self, vehicle: &str) -> PyResult<(Vec<(f64, f64)>, String)> {
        let options = mechnet::AnalyzeOptions { vehicles: vec![vehicle.to_owned()], ..Default::default() };
        self.vehicle(vehicle)?;
        let report = self.module.analyze(&options).map_err(bad_request)?;
        let v = &report.vehicles[0];
        Ok((v.poles.iter().map(|p| (p.re, p.im)).collect(), v.stability.to_owned()))
    }

    /// A simulation over `road` as the JSON `mechnet simulate --json --histories` prints.
    #[pyo3(signature = (vehicle, road, until = 5.0, dt = 1e-3, outputs = None))]
    fn simulate(
        &self,
        py: Python<'_>,
        vehicle: &str,
        road: &str,
        until: f64,
        dt: f64,
        outputs: Option<Vec<String>>,
    ) -> PyResult<String> {
        let options = mechnet::SimulateOptions {
            vehicles: vec![vehicle.to_owned()],
            road: road.to_owned(),
            until,
            dt,
            outputs: outputs.unwrap_or_default(),
            histories: true,
        };
        let module = &self.module;
        let report = py.detach(|| module.simulate(&options)).map_err(bad_request)?;
        Ok(serde_json::to_string(&report).expect("reports serialise"))
    }

    /// The module at new parameter values (SI), without parsing or lowering again.
    fn with_values(&self, py: Python<'_>, values: HashMap<String, f64>) -> PyResult<Module> {
        let mut values: Vec<(&str, f64)> = values.iter().map(|(n, v)| (n.as_str(), *v)).collect();
        values.sort_by(|a, b| a.0.cmp(b.0));
        let module = &self.module;
        let result = py.detach(|| module.with_values(&values));
        match result {
            Ok(m) => Ok(Module { module: Arc::new(m), sources: self.sources.clone() }),
            Err(mechnet::ValueError::UnknownParameter(name)) => {
                Err(not_found("parameter", &name, self.module.parameters().iter().map(|p| p.name.clone()).collect()))
            }
            Err(e) => Err(PyValueError::new_err(e.to_string())),
        }
    }

    /// The file's studies (or those named) optimised, as `mechnet optimize --json` reports them.
    #[pyo3(signature = (studies = None))]
    fn optimize(&self, py: Python<'_>, studies: Option<Vec<String>>) -> PyResult<String> {
        let request = mechnet::OptimizeOptions { studies: studies.unwrap_or_default(), ..Default::default() };
        let module = &self.module;
        let report = py.detach(|| module.optimize(&request)).map_err(bad_request)?;
        Ok(serde_json::to_string(&report).expect("reports serialise"))
    }

    /// The file's searches (or those named) as `mechnet search --json` reports them: all
    /// candidates, or shard `(i, n)` of them.
    #[pyo3(signature = (searches = None, shard = None, threads = None))]
    fn search(
        &self,
        py: Python<'_>,
        searches: Option<Vec<String>>,
        shard: Option<(usize, usize)>,
        threads: Option<usize>,
    ) -> PyResult<String> {
        let options = mechnet::search::SearchOptions {
            searches: searches.unwrap_or_default(),
            threads,
            shard,
            count_only: false,
            progress: None,
        };
        let module = &self.module;
        let report = py.detach(|| module.search(&options)).map_err(bad_request)?;
        Ok(serde_json::to_string(&report).expect("reports serialise"))
    }

    /// Network `name`'s admittance realised, as one entry of `mechnet synthesize --json`.
    #[pyo3(signature = (name, series_parallel = false))]
    fn synthesize(&self, py: Python<'_>, name: &str, series_parallel: bool) -> PyResult<String> {
        self.network(name)?;
        let module = &self.module;
        let topology = if series_parallel { Topology::SeriesParallel } else { Topology::Any };
        let entry = py.detach(|| module.synthesize(name, topology)).map_err(bad_request)?;
        Ok(serde_json::to_string(&entry).expect("reports serialise"))
    }

    /// The file's checks as `mechnet check --json` reports them (one file's `checks`).
    fn check(&self, py: Python<'_>) -> String {
        let module = &self.module;
        let reports = py.detach(|| module.check());
        serde_json::to_string(&reports).expect("reports serialise")
    }
}

/// Shard results (JSON texts of `search(shard=…)`) merged into the unsharded result.
#[pyfunction]
fn merge(py: Python<'_>, reports: Vec<String>) -> PyResult<String> {
    let parsed: Vec<mechnet::search::SearchReport> = reports
        .iter()
        .map(|r| mechnet::search::SearchReport::from_json(r).map_err(|e| PyValueError::new_err(e.to_string())))
        .collect::<PyResult<_>>()?;
    let merged = py.detach(|| mechnet::search::merge(&parsed)).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(serde_json::to_string(&merged).expect("reports serialise"))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Module>()?;
    m.add_function(wrap_pyfunction!(compile, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    m.add("CompileError", m.py().get_type::<CompileError>())?;
    Ok(())
}
