"""The Python package against independent Python truth: python-control on the exported
state space, numpy on the network's own element equations, scipy's lsim against simulate."""

import pathlib

import numpy as np
import pytest

import mechnet

ROOT = pathlib.Path(__file__).resolve().parents[3]
FSAE = ROOT / "networks" / "fsae.mnet"


@pytest.fixture(scope="module")
def fsae():
    return mechnet.load(str(FSAE))


def test_admittance_equals_the_element_equations(fsae):
    # series = (damper(c) | spring(k1)) -- (inerter(b) | spring(k2)), Table 1 values.
    c, k1, b, k2 = 1200.0, 48e3, 20.0, 24e3
    s = 1j * 2 * np.pi * np.logspace(-1, 2, 50) + 0.3
    truth = 1 / (1 / (c + k1 / s) + 1 / (b * s + k2 / s))
    q = fsae.network("series").admittance
    assert np.allclose(q(s), truth, rtol=1e-12, atol=0)
    assert q.den[-1] == 1.0 and "k1" in q.symbolic
    assert fsae.network("series").positive_real


def test_state_space_poles_and_responses_equal_python_control(fsae):
    control = pytest.importorskip("control")
    for name in ["base_quarter", "series_quarter", "base_roll", "base_pitch"]:
        car = fsae.vehicle(name)
        a, b, c, d = car.state_space()
        assert a.shape == (len(car.states), len(car.states))
        sys = control.ss(a, b, c, d)
        theirs = np.sort_complex(control.poles(sys))
        ours = np.sort_complex(car.poles())
        assert np.allclose(theirs, ours, rtol=1e-9, atol=1e-9), name
        hz = np.logspace(0, 1.3, 40)
        u, y = 0, car.outputs.index(car.outputs[0])
        h = car.frequency_response(car.inputs[u], car.outputs[y], hz=hz).response
        g = control.ss(a, b[:, [u]], c[[y], :], d[[y], [u]])
        ref = np.array([complex(control.evalfr(g, 2j * np.pi * f)) for f in hz]).ravel()
        assert np.allclose(h, ref, rtol=1e-9, atol=1e-12), name
        named = car.to_control()
        assert list(named.input_labels) == car.inputs and list(named.output_labels) == car.outputs


def test_simulation_equals_scipy_lsim():
    signal = pytest.importorskip("scipy.signal")
    src = FSAE.read_text().replace('table("kerb.csv")', "flat") + "road held = step(height = 0.02 m, at = 0 s)\n"
    m = mechnet.compile(src)
    sim = m.simulate("series_quarter", road="held", until=2.0, dt=1e-3, outputs=["zs"])
    car = m.vehicle("series_quarter")
    a, b, c, d = car.state_space()
    u, y = car.inputs.index("zr"), car.outputs.index("zs")
    t = sim.time
    _, out, _ = signal.lsim((a, b[:, [u]], c[[y], :], d[[y], [u]]), U=np.full(len(t), 0.02), T=t)
    assert np.allclose(sim["zs"], out, rtol=1e-6, atol=1e-9)
    assert sim.output_labels == ["zs"] and np.array_equal(sim.outputs, sim["zs"])
    assert sim.summaries["zs"]["peak"] == pytest.approx(np.max(np.abs(out)), rel=1e-6)


def test_bad_input_raises_compile_error_with_located_diagnostics():
    with pytest.raises(mechnet.CompileError) as e:
        mechnet.compile("param k = 24 kN/m\nnetwork a = spring(q) | damper(k)\n")
    d = e.value.diagnostics
    codes = [x["code"] for x in d]
    assert "undefined-name" in codes and "wrong-dimension" in codes
    first = d[0]
    assert (first["line"], first["column"]) == (2, 20) and "^" in first["rendered"]


def test_imports_overrides_and_checks():
    car = (ROOT / "networks" / "car.mnet").read_text()
    src = (
        'import "car.mnet"\nnetwork p = spring(k) | damper(c) | inerter(15 kg)\n'
        "vehicle pq = fsae_quarter { strut = p }\n"
        "check c1 {\n  stable(pq)\n  static_stiffness(p) == 30 kN/m ± 0.1 %\n}\n"
    )
    m = mechnet.compile(src, files={"car.mnet": car}, set={"k": "30 kN/m"})
    [report] = m.check()
    assert report["passed"] and report["name"] == "c1"
    m = mechnet.compile(src, files={"car.mnet": car}, set={"k": 24e3})
    [report] = m.check()
    assert not report["passed"]
    assert report["assertions"][1]["lhs"] == pytest.approx(24e3)
    with pytest.raises(KeyError):
        m.vehicle("nowhere")


def test_with_values_equals_compiling_with_the_values_set(fsae):
    # The module re-evaluated in place is the file compiled with the same values set.
    re = fsae.with_values({"k": 26e3, "b": 12.5})
    set_ = mechnet.load(str(FSAE), set={"k": 26e3, "b": 12.5})
    for name in ["series_quarter", "base_roll"]:
        for ours, theirs in zip(re.vehicle(name).state_space(), set_.vehicle(name).state_space()):
            assert np.array_equal(ours, theirs), name
    q = re.network("series").admittance
    assert np.array_equal(q.num, set_.network("series").admittance.num)
    with pytest.raises(KeyError):
        fsae.with_values({"no_such": 1.0})
    with pytest.raises(ValueError):
        fsae.with_values({"b": -1.0})


def test_optimize_finds_the_scanned_optimum():
    # One damping varied for J1: the study's optimum is where a scan of with_values puts it.
    text = (
        "param c = 1200 N*s/m in 300 N*s/m .. 4000 N*s/m\n"
        "network strut = spring(24 kN/m) | damper(c)\n"
        "vehicle scan_quarter = quarter_car {\n  sprung_mass = 250 kg\n  unsprung_mass = 35 kg\n"
        "  tyre_stiffness = 150 kN/m\n  strut = strut\n}\n"
        "optimize j1 {\n  vehicle = scan_quarter\n  vary = c\n  minimize = J1\n  method = direct\n}\n"
    )
    m = mechnet.compile(text)
    report = m.optimize()
    assert report["schema"] == "mechnet/1"
    best = report["studies"][0]["variables"][0]["optimum"]
    control = pytest.importorskip("control")

    def j1(c):
        car = m.with_values({"c": c}).vehicle("scan_quarter")
        a, b, cc, d = car.state_space()
        u, y = car.inputs.index("zr"), car.outputs.index("zs_acc")
        # White road velocity into the road displacement: the integrator 1/s ahead of the car.
        sys = control.ss(a, b[:, [u]], cc[[y], :], d[[y], [u]]) * control.tf([1], [1, 0])
        w = np.logspace(-2, 4, 4000)
        mag = np.ravel(control.frequency_response(sys, w).magnitude)
        return (getattr(np, "trapezoid", None) or np.trapz)(mag**2, w)

    grid = np.linspace(300, 4000, 75)
    scan = grid[np.argmin([j1(c) for c in grid])]
    assert abs(best - scan) <= 50.0 + 1e-9, (best, scan)


def test_search_shards_on_a_dask_cluster_merge_into_the_unsharded_result():
    distributed = pytest.importorskip("dask.distributed")
    import importlib.util

    spec = importlib.util.spec_from_file_location("dask_search", ROOT / "crates" / "mechnet-python" / "examples" / "dask_search.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    path = str(ROOT / "networks" / "search.mnet")
    whole = mechnet.load(path).search()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            merged = example.run(path, 4, client)

    def comparable(report):
        s = dict(report["searches"][0])
        s.pop("seconds")
        return s

    assert comparable(merged) == comparable(whole)
    assert merged["searches"][0]["ranking"][0]["rank"] == 1


def test_a_rate_feedthrough_is_kept_whole_or_refused_by_name():
    # Tyre damping with an inerter strut: the body acceleration responds to the road's rate.
    src = """
network parallel = spring(24 kN/m) | damper(1200 N*s/m) | inerter(20 kg)
vehicle q = quarter_car {
  sprung_mass    = 63 kg
  unsprung_mass  = 12 kg
  tyre_stiffness = 70 kN/m
  tyre_damping   = 300 N*s/m
  strut          = parallel
}
"""
    car = mechnet.compile(src).vehicle("q")
    with pytest.raises(ValueError, match=r"zr -> zs_acc \(D1 = "):
        car.state_space()
    with pytest.raises(ValueError, match="state_space_with_rate"):
        car.to_control()
    a, b, c, d, d1 = car.state_space_with_rate()
    u, y = car.inputs.index("zr"), car.outputs.index("zs_acc")
    s = 2j * np.pi * 5.0
    whole = (c @ np.linalg.solve(s * np.eye(len(a)) - a, b) + d + s * d1)[y, u]
    # An independent solve of the two masses: (ms s² + Q s) zs = Q s zu, and the wheel's
    # balance with the tyre (kt + ct s) (zr − zu), Q(s) = k/s + c + b s.
    ms, mu, kt, ct = 63.0, 12.0, 70e3, 300.0
    q = 24e3 / s + 1200.0 + 20.0 * s
    m = np.array([[ms * s**2 + q * s, -q * s], [-q * s, mu * s**2 + q * s + kt + ct * s]])
    zs, _ = np.linalg.solve(m, np.array([0.0, kt + ct * s]))
    assert abs(whole - s**2 * zs) < 1e-9 * abs(s**2 * zs)
    h = car.frequency_response("zr", "zs_acc", hz=[5.0]).response[0]
    assert abs(h - whole) < 1e-9 * abs(whole)


def test_synthesize_realises_an_admittance_that_numpy_confirms():
    # A biquadratic minimum function: Bott and Duffin's eight elements in series and parallel,
    # seven in a bridge.
    m = mechnet.compile("network q = admittance((1000*s^2 + 4000*s + 9000) / (s^2 + s + 1))\n")
    r = m.synthesize("q", series_parallel=True)["realisation"]
    assert r["method"] == "bott-duffin" and r["elements"] == 8 and r["series_parallel"]
    entry = m.synthesize("q")
    r = entry["realisation"]
    assert entry["positive_real"] and r["method"] == "bott-duffin-bridge" and r["elements"] == 7
    assert not r["series_parallel"]
    # The realised network, compiled from its text, against Q(s) evaluated by numpy.
    realised = mechnet.compile(r["mnet"]).network(r["name"]).admittance
    s = 1j * np.logspace(-2, 2, 40)
    assert np.allclose(realised(s), (1000 * s**2 + 4000 * s + 9000) / (s**2 + s + 1), rtol=1e-12, atol=0)
    # A minimum function at ω² = 3 ± √5: values to 17 digits, and how close they come.
    text = "(s^4 + s^3 + 5*s^2 + 2*s + 4) / (s^4 + s^3 + 8*s^2 + 2*s + 4)"
    r = mechnet.compile(f"network q = admittance({text})\n").synthesize("q")["realisation"]
    assert not r["exact"] and r["relative_error"] < 1e-15
    realised = mechnet.compile(r["mnet"]).network(r["name"]).admittance
    w = 1j * np.logspace(-2, 2, 40)
    target = (w**4 + w**3 + 5 * w**2 + 2 * w + 4) / (w**4 + w**3 + 8 * w**2 + 2 * w + 4)
    # Evaluating the recompiled degree-18 N/D from its coefficients in f64 costs digits
    # (about 2e-13 here); the exact closeness is relative_error's.
    assert np.allclose(realised(w), target, rtol=1e-11, atol=0)
    bad = mechnet.compile("network q = admittance((s - 1) / (s + 1))\n").synthesize("q")
    assert not bad["positive_real"] and "realisation" not in bad and bad["witness"]
    with pytest.raises(KeyError):
        m.synthesize("nowhere")
