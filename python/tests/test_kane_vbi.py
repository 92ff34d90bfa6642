"""The Python package against the command line: the same vehicle matrices, the same run, the
same sweep rows, the same error messages, and a step loop of our own that gives the run's DAF.

The command line is the `vbi` binary of this checkout (`target/debug/vbi`, which
`cargo test --workspace` builds), or the one named by the `VBI` environment variable.

Tolerance: 1e-12 relative throughout. Both front ends call the same library functions on the
same inputs, so their numbers agree to the last bit unless one of them takes another path; the
JSON text in between round-trips every float exactly (shortest representation both ways).
1e-12 still catches any real difference (another step, another vehicle, another static load
choice moves these numbers by 1e-4 or more) while leaving room for a rounding-level difference
of summation order should the library ever reorder one.
"""

import json
import math
import os
import pathlib
import subprocess
import warnings

import numpy as np
import pytest

import kane_vbi

ROOT = pathlib.Path(__file__).resolve().parents[2]
VBI = os.environ.get("VBI", str(ROOT / "target" / "debug" / "vbi"))
RTOL = 1e-12


def vbi(*args, code=0):
    """Run the command line; its stdout, or its stderr when `code` is not 0."""
    assert os.path.isfile(VBI), f"no `vbi` binary at {VBI}: run `cargo build -p vbi` or set VBI"
    p = subprocess.run([VBI, *map(str, args)], capture_output=True, text=True)
    assert p.returncode == code, (p.returncode, p.stderr)
    return p.stdout if code == 0 else p.stderr


def assert_same(a, b, where="document"):
    """Equal documents: same keys and strings, numbers within RTOL, arrays compared whole."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        assert a.shape == b.shape, where
        scale = max(np.max(np.abs(b), initial=0.0), 1e-300)
        assert np.max(np.abs(a - b), initial=0.0) <= RTOL * scale, where
    elif isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), (where, a.keys(), b)
        for k in a:
            assert_same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert math.isclose(a, b, rel_tol=RTOL, abs_tol=0.0) or a == b, (where, a, b)
    else:
        assert a == b, (where, a, b)


@pytest.mark.parametrize("vehicle,loads", [
    ("b-double", None),
    ("rigid-2", "equilibrium"),
    (str(ROOT / "vehicles" / "ron" / "sa5.ron"), "given"),
])
def test_vehicle_matrices_equal_the_command_line(vehicle, loads):
    py = kane_vbi.vehicle_matrices(vehicle, static_loads=loads)
    cli = json.loads(vbi("vehicle", "matrices", vehicle, "--json",
                         *(["--static-loads", loads] if loads else [])))
    n = len(cli["dofs"])
    for key in ("mass", "damping", "stiffness"):
        assert py[key].shape == (n, n)
    assert_same(py, cli)
    # M is symmetric positive definite: a check on the numbers that does not come from the CLI.
    assert np.allclose(py["mass"], py["mass"].T, rtol=0, atol=0)
    assert np.all(np.linalg.eigvalsh(py["mass"]) > 0)


SCENARIO = {"vehicle": "rigid-2", "spans": 2, "speed_kmh": 120.0, "roughness": "H", "seed": 7}
CLI_OPTIONS = ["--vehicle", "rigid-2", "--spans", 2, "--speed-kmh", 120, "--roughness", "H",
               "--seed", 7]


def test_run_from_a_dict_equals_vbi_run_json():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        py = kane_vbi.run(SCENARIO)
    cli = json.loads(vbi("run", *CLI_OPTIONS, "--json"))
    assert_same(py, cli)
    assert len(py["spans"]) == 2 and py["spans"][0]["daf"] > 0.5


def test_run_from_a_ron_file_and_read_back_scenario(tmp_path):
    f = tmp_path / "s.ron"
    f.write_text("(vehicle: \"sa6\", spans: 1, speed_kmh: 80.0, hog_mm: Some(35.0))\n")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        py = kane_vbi.run(f)
        # The `scenario` of the result, given back as a dict, runs the same crossing.
        again = kane_vbi.run(py["scenario"])
    cli = json.loads(vbi("run", "--scenario", f, "--json"))
    assert_same(py, cli)
    assert_same(again, py)


def test_histories_give_the_run_s_daf():
    r = kane_vbi.run({"vehicle": "rigid-2", "spans": 2, "speed_kmh": 90.0}, history=True)
    h = r["history"]
    assert h["t_s"].shape == (r["steps"] + 1,)
    assert h["moment_nm"].shape == (2, r["steps"] + 1)
    assert h["vehicle"].shape[0] == len(h["dofs"]) == 4
    for k, span in enumerate(r["spans"]):
        # The DAF is the largest total midspan moment over the largest static one.
        daf = h["moment_nm"][k].max() / span["max_static_moment_nm"]
        assert math.isclose(daf, span["daf"], rel_tol=RTOL)


def test_step_loop_reproduces_the_run_s_daf():
    scenario = {"vehicle": "rigid-2", "spans": 3, "speed_kmh": 100.0, "roughness": "C"}
    r = kane_vbi.run(scenario)
    # The run's step (the step check may have halved the default one), given explicitly.
    c = kane_vbi.Crossing({**scenario, "dt_s": r["dt_s"]})
    assert c.dt == r["dt_s"] and c.steps == r["steps"] and c.spans == 3
    peak = c.state()["moment"]
    for _ in range(c.steps):
        c.step()
        s = c.state()
        peak = np.maximum(peak, s["moment"])
    assert s["step"] == r["steps"]
    # The whole vehicle has left the bridge: every tyre is off it.
    assert all(k is None for k in s["tyre_span"])
    static = c.static_peaks()
    for k, span in enumerate(r["spans"]):
        assert math.isclose(static[k, 0], span["max_static_moment_nm"], rel_tol=RTOL)
        assert math.isclose(peak[k] / static[k, 0], span["daf"], rel_tol=RTOL)


def cli_error(*args, code=2):
    """The command line's message without its `error: ` prefix (its exit code `code`)."""
    text = vbi(*args, code=code)
    assert text.startswith("error: "), text
    return text[len("error: "):].rstrip("\n")


def test_errors_are_exceptions_with_the_command_line_s_message(tmp_path):
    with pytest.raises(kane_vbi.InputError) as e:
        kane_vbi.vehicle_matrices("no-such-truck")
    assert str(e.value) == cli_error("vehicle", "matrices", "no-such-truck", "--json")

    with pytest.raises(kane_vbi.InputError) as e:
        kane_vbi.run({"vehicle": "rigid-2", "speed_kmh": 900.0})
    assert str(e.value) == cli_error("run", "--vehicle", "rigid-2", "--speed-kmh", 900)
    assert "speed_kmh" in str(e.value)

    bad = tmp_path / "bad.ron"
    bad.write_text("(vehicle: \"rigid-2\", spanz: 3)\n")
    with pytest.raises(kane_vbi.InputError) as e:
        kane_vbi.run(bad)
    assert str(e.value) == cli_error("run", "--scenario", bad)

    missing = tmp_path / "missing.ron"
    with pytest.raises(kane_vbi.InputError) as e:
        kane_vbi.Crossing(missing)
    assert str(e.value) == cli_error("run", "--scenario", missing)
    # An exception of Python's own kind, too.
    assert isinstance(e.value, ValueError)


def test_a_dict_is_refused_as_its_ron_would_be():
    with pytest.raises(kane_vbi.InputError, match=r"field `spanz`: unknown field `spanz`"):
        kane_vbi.run({"vehicle": "rigid-2", "spanz": 3})
    with pytest.raises(kane_vbi.InputError, match=r"field `spans`: invalid type"):
        kane_vbi.run({"spans": "three"})
    with pytest.raises(kane_vbi.InputError, match=r"scenario: Out of range float values"):
        kane_vbi.run({"vehicle": "rigid-2", "speed_kmh": float("nan")})
    with pytest.raises(kane_vbi.InputError, match=r"static_loads"):
        kane_vbi.vehicle_matrices("rigid-2", static_loads="heavy")


STUDY = """(
    name: "py",
    base: (vehicle: "rigid-2", spans: 1, span_length_m: 20.0),
    speed_kmh: [60.0, 90.0],
    hog_mm: [0.0, 30.0],
)
"""


def test_sweep_rows_equal_the_command_line_s(tmp_path):
    study = tmp_path / "study.ron"
    study.write_text(STUDY)
    rows, report = kane_vbi.sweep(study, tmp_path / "py.csv")
    assert report["cases"] == 4 and report["computed"] == 4 and report["complete"]
    vbi("sweep", "--study", study, "--out", tmp_path / "cli.csv", "--quiet")
    cli_rows, _ = kane_vbi.sweep(study, tmp_path / "cli.csv")  # resumes: reads, computes none
    assert_same(rows, cli_rows)
    assert sorted({(r["speed_kmh"], r["hog_mm"]) for r in rows}) == [
        (60.0, 0.0), (60.0, 30.0), (90.0, 0.0), (90.0, 30.0)]
    # A dict of the same study gives the same rows (and resumes the same file).
    again, report = kane_vbi.sweep(
        {"name": "py", "base": {"vehicle": "rigid-2", "spans": 1, "span_length_m": 20.0},
         "speed_kmh": [60.0, 90.0], "hog_mm": [0.0, 30.0]},
        tmp_path / "py.csv")
    assert report["resumed"] == 4 and report["computed"] == 0
    assert_same(again, rows)


def test_an_output_that_cannot_be_written_is_an_output_error(tmp_path):
    study = tmp_path / "study.ron"
    study.write_text(STUDY)
    for out in (tmp_path, tmp_path / "no-such-dir" / "x.csv"):
        with pytest.raises(kane_vbi.OutputError) as e:
            kane_vbi.sweep(study, out)
        assert str(e.value) == cli_error("sweep", "--study", study, "--out", out, "--quiet",
                                         code=1)
        assert isinstance(e.value, OSError)
