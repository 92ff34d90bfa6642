"""The walk-through of docs/python.md runs: its Python blocks, in order, in one namespace (as a
notebook would), in a directory of their own for the files they write."""

import pathlib
import re
import warnings

DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "python.md"


def test_the_walk_through_runs(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)
    assert len(blocks) >= 5, "the walk-through's blocks were not found"
    monkeypatch.chdir(tmp_path)
    namespace = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        for i, code in enumerate(blocks):
            exec(compile(code, f"{DOC.name} block {i + 1}", "exec"), namespace)
    # What the blocks claim in their comments, checked on what they computed.
    r, h = namespace["r"], namespace["h"]
    assert abs(h["moment_nm"][0].max() / r["spans"][0]["max_static_moment_nm"]
               - r["spans"][0]["daf"]) <= 1e-12 * r["spans"][0]["daf"]
    assert len(namespace["rows"]) == 3 and (tmp_path / "speeds.csv").is_file()
    assert namespace["v"]["dofs"][:3] == ["tractor.z", "tractor.pitch", "lead_trailer.pitch"]
    assert namespace["bumpy"]["scenario"]["profile_csv"] == namespace["bump"].tolist()
    at = namespace["at"]
    assert at["history"]["section_columns"] == ["M_x7_nm", "V_x7_n", "y_x7_m", "a_x7_ms2",
                                                "R1_n", "R2_n"]
    assert at["history"]["sections"].shape == (6, at["steps"] + 1)
    tw = namespace["tw"]
    assert tw["history"]["section_columns"] == ["theta1_rad", "Mleft1_nm", "Mright1_nm"]
    assert abs(tw["history"]["sections"][0]).max() == tw["torsion"][0]["max_abs_twist_rad"]
    shared = namespace["shared"]
    assert [(g["name"], g["axles"]) for g in shared["load_sharing"]] == [
        ("body.drive", ["drive_1", "drive_2"])]
    lanes = namespace["lanes"]
    assert [r["lane_offset_m"] for r in lanes] == [0, 1.75]
    assert all(r["load_sharing"].startswith("body.drive ") for r in lanes)
    samples, watched = namespace["samples"], namespace["watched"]
    assert len(samples) == watched["steps"] + 1
    daf = max(e["moment"][0] for e in samples) / watched["spans"][0]["max_static_moment_nm"]
    assert abs(daf - watched["spans"][0]["daf"]) <= 1e-12 * daf
    assert namespace["stopped"].startswith("stopped at t = 1.0")
    assert namespace["failure"].startswith("the solution diverged at t = 0.398 s (step 199)")
