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


def test_section_and_reaction_histories_are_the_command_line_s(tmp_path):
    # The columns of `sections_m` in memory equal those `vbi run --history` writes, by name.
    f = tmp_path / "sections.ron"
    f.write_text('(vehicle: "rigid-2", spans: 2, speed_kmh: 90.0, sections_m: Some([7.0, 28.0]))\n')
    with warnings.catch_warnings():
        # The section over the pier has no sagging DAF (its static sagging moment is zero).
        warnings.simplefilter("ignore", RuntimeWarning)
        h = kane_vbi.run(f, history=True)["history"]
    csv = tmp_path / "history.csv"
    vbi("run", "--scenario", f, "--history", csv)
    names = csv.read_text().splitlines()[0].split(",")
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    # Four per section (moment, shear, deflection, acceleration), then one per support.
    assert h["section_columns"] == names[-(2 * 4 + 3):]
    assert h["sections"].shape == (11, len(h["t_s"]))
    for k, name in enumerate(h["section_columns"]):
        assert_same(h["sections"][k], table[:, names.index(name)], name)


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
    # JSON has no NaN: the message names the field as the command line's checks do.
    with pytest.raises(kane_vbi.InputError,
                       match=r"^scenario field `speed_kmh`: must be finite, got nan$"):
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


def test_a_sweep_whose_tyres_lift_off_warns_and_flags_the_rows(tmp_path):
    """`sa5` on a Class D road at 140 km/h pulls on the road with its glued tyres: the rows
    name the tyres and the sweep warns; on a smooth road neither."""
    study = {"name": "lift", "base": {"vehicle": "sa5", "spans": 1, "span_length_m": 16.0},
             "speed_kmh": [140.0], "roughness": [None, "D"]}
    with pytest.warns(RuntimeWarning, match=r"on 1 case\(s\) a tyre lifted off"):
        rows, report = kane_vbi.sweep(study, tmp_path / "lift.csv")
    assert report["lifted_cases"] == 1
    flags = {r["roughness"]: (r["lift_off"], r["min_tyre_force_ratio"]) for r in rows}
    assert flags["none"][0] == "" and flags["none"][1] > 0
    assert "steer" in flags["D"][0] and flags["D"][1] < 0


def test_an_output_that_cannot_be_written_is_an_output_error(tmp_path):
    study = tmp_path / "study.ron"
    study.write_text(STUDY)
    for out in (tmp_path, tmp_path / "no-such-dir" / "x.csv"):
        with pytest.raises(kane_vbi.OutputError) as e:
            kane_vbi.sweep(study, out)
        assert str(e.value) == cli_error("sweep", "--study", study, "--out", out, "--quiet",
                                         code=1)
        assert isinstance(e.value, OSError)


def test_numpy_values_stand_for_numbers_and_lists():
    # The same scenario with Python numbers and lists, and with numpy scalars and arrays of
    # other dtypes: one JSON document, so the same run to the bit (assert_same falls back to
    # ==, and the two documents must be equal anyway).
    plain = {"vehicle": "rigid-2", "span_lengths_m": [24.0, 30.0], "speed_kmh": 80.5,
             "seed": 3, "roughness": "C", "damping": {"PerMode": [0.01, 0.02]}}
    numpy = {"vehicle": "rigid-2", "span_lengths_m": np.array([24, 30], dtype=np.int32),
             "speed_kmh": np.float32(80.5), "seed": np.uint8(3), "roughness": "C",
             "damping": {"PerMode": np.array([0.01, 0.02])}}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        a, b = kane_vbi.run(plain), kane_vbi.run(numpy)
    assert a == b
    assert b["scenario"]["span_lengths_m"] == [24.0, 30.0] and b["scenario"]["seed"] == 3
    # A NaN inside an array is refused as a NaN in a list is.
    with pytest.raises(kane_vbi.InputError,
                       match=r"^scenario field `span_lengths_m\[1\]`: must be finite, got nan$"):
        kane_vbi.run({"vehicle": "rigid-2", "span_lengths_m": np.array([28.0, np.nan])})


def test_a_numpy_study_sweeps_the_rows_of_its_list_twin(tmp_path):
    base = {"vehicle": "rigid-2", "span_length_m": 20.0}
    listed, _ = kane_vbi.sweep({"name": "np", "base": base, "speed_kmh": [60.0, 90.0],
                                "spans": [1, 2]}, tmp_path / "list.csv")
    arrays, _ = kane_vbi.sweep({"name": "np", "base": base,
                                "speed_kmh": np.linspace(60.0, 90.0, 2),
                                "spans": np.arange(1, 3)}, tmp_path / "numpy.csv")
    assert len(listed) == 6 and arrays == listed  # 2 speeds x (1 + 2 spans) rows


# A road that climbs 500 m over 2 m, 10 m into a single span: the vehicle follows it past the
# divergence bound of 100 m, the integration stops (exit 3 of `vbi run`).
CLIFF = np.array([[0.0, 0.0], [10.0, 0.0], [12.0, 500.0], [40.0, 500.0]])


def csv_text(table):
    """A table's file as a user writes it, each number in the form that reads back exactly."""
    return "x_m,elevation_m\n" + "".join(f"{x!r},{y!r}\n" for x, y in table.tolist())


def test_a_profile_given_as_an_array_runs_as_its_csv_file(tmp_path):
    table = np.array([[0.0, 0.0], [10.0, 0.0], [10.5, 0.004], [11.0, 0.0], [60.0, 0.0]])
    csv_file = tmp_path / "bump.csv"
    csv_file.write_text(csv_text(table))
    scenario_file = tmp_path / "bump.ron"
    scenario_file.write_text(f'(vehicle: "rigid-2", spans: 1, speed_kmh: 70.0, '
                             f'profile_csv: Some("{csv_file}"))\n')
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        py = kane_vbi.run({"vehicle": "rigid-2", "spans": 1, "speed_kmh": 70.0,
                           "profile_csv": table})
        cli = json.loads(vbi("run", "--scenario", scenario_file, "--json"))
        # The result holds the table it ran with, and runs again from it.
        assert py["scenario"]["profile_csv"] == table.tolist()
        again = kane_vbi.run(py["scenario"])
        smooth = kane_vbi.run({"vehicle": "rigid-2", "spans": 1, "speed_kmh": 70.0})
    assert_same(again, py)
    cli["scenario"]["profile_csv"] = table.tolist()
    assert_same(py, cli)
    # The 4 mm bump did reach the model: the tyre forces differ from a smooth road's.
    assert py["tyres"] != smooth["tyres"]
    # A table the library would refuse is refused naming the field.
    with pytest.raises(kane_vbi.InputError, match=r"field `profile_csv`: x must increase"):
        kane_vbi.run({"vehicle": "rigid-2", "profile_csv": [[0.0, 0.0], [0.0, 1.0]]})
    with pytest.raises(kane_vbi.InputError, match=r"field `hog_csv`: a table needs"):
        kane_vbi.Crossing({"vehicle": "rigid-2", "hog_csv": np.zeros(5)})


def test_a_numerical_failure_is_a_numerical_error_with_the_command_line_s_message(tmp_path):
    csv_file = tmp_path / "cliff.csv"
    csv_file.write_text(csv_text(CLIFF))
    scenario_file = tmp_path / "cliff.ron"
    scenario_file.write_text(f'(vehicle: "rigid-2", spans: 1, profile_csv: Some("{csv_file}"))\n')
    message = cli_error("run", "--scenario", scenario_file, code=3)
    assert "diverged" in message
    with pytest.raises(kane_vbi.NumericalError) as e:
        kane_vbi.run({"vehicle": "rigid-2", "spans": 1, "profile_csv": CLIFF})
    assert str(e.value) == message
    assert isinstance(e.value, ArithmeticError)
    # A loop of one's own meets the same failure at the step where it happens.
    c = kane_vbi.Crossing({"vehicle": "rigid-2", "spans": 1, "profile_csv": CLIFF})
    with pytest.raises(kane_vbi.NumericalError, match=r"diverged"):
        for _ in range(c.steps):
            c.step()
    assert 0 < c.state()["step"] < c.steps


def test_an_observer_sees_the_run_s_history_and_its_progress():
    scenario = {"vehicle": "rigid-2", "spans": 2, "speed_kmh": 90.0}
    events = []
    r = kane_vbi.run(scenario, history=True, observer=events.append)
    h = r["history"]
    kinds = [e["event"] for e in events]
    # The samples after the last `begin` are those of the result: the history, row by row.
    last = len(kinds) - 1 - kinds[::-1].index("begin")
    begin, samples = events[last], events[last + 1:]
    samples = [e for e in samples if e["event"] == "sample"]
    assert begin["spans"] == 2 and begin["tyres"] == h["tyres"] and begin["dofs"] == h["dofs"]
    assert len(samples) == r["steps"] + 1
    assert np.array_equal([e["time"] for e in samples], h["t_s"])
    assert np.array_equal(np.array([e["moment"] for e in samples]).T, h["moment_nm"])
    assert np.array_equal(np.array([e["tyre_forces"] for e in samples]).T, h["tyre_force_n"])
    assert np.array_equal(np.array([e["vehicle"] for e in samples]).T, h["vehicle"])
    # Progress of every run, the step check's compared run (twice the step, half the steps)
    # first, each starting at step 0 of its own count.
    progress = [(e["step"], e["steps"]) for e in events if e["event"] == "progress"]
    assert progress[0][0] == 0 and (0, r["steps"]) in progress
    # Watching changes nothing: the same document as an unobserved run.
    plain = kane_vbi.run(scenario, history=True)
    del r["history"], plain["history"]
    assert r == plain


def test_an_observer_that_raises_stops_the_run():
    class Enough(Exception):
        pass

    seen = []

    def observer(event):
        seen.append(event["event"])
        if seen.count("sample") == 10:
            raise Enough("ten samples")

    with pytest.raises(Enough, match="ten samples"):
        kane_vbi.run({"vehicle": "rigid-2", "spans": 1}, observer=observer)
    # Nothing was called after the exception: the run stopped there.
    assert seen.count("sample") == 10 and seen[-1] == "sample"


def test_load_sharing_equals_the_command_line_s_by_group():
    """`run(..., load_sharing=True)` has the `load_sharing` of `vbi run --load-sharing --json`,
    group by group (matched by name), and refuses several vehicles as the command line does."""
    scenario = {"vehicle": "rigid-3", "spans": 1, "span_length_m": 16.0, "modes": 4,
                "dt_s": 1e-3, "roughness": "B"}
    doc = kane_vbi.run(scenario, load_sharing=True)
    cli = json.loads(vbi("run", "--vehicle", "rigid-3", "--spans", 1, "--span-length-m", 16,
                         "--modes", 4, "--dt", 1e-3, "--roughness", "B", "--load-sharing",
                         "--json"))
    mine = {g["name"]: g for g in doc["load_sharing"]}
    theirs = {g["name"]: g for g in cli["load_sharing"]}
    assert mine.keys() == theirs.keys() and mine
    for name in mine:
        assert_same(mine[name], theirs[name], name)
    assert_same(doc["spans"], cli["spans"], "spans")
    # Without the option, no `load_sharing` key, as on the command line.
    assert "load_sharing" not in kane_vbi.run(scenario)
    with pytest.raises(kane_vbi.InputError, match="several"):
        kane_vbi.run({**scenario, "platoon": {"vehicles": 2, "gap_m": 5.0}}, load_sharing=True)
