"""kane-vbi from Python: vehicle matrices, crossings (DAF per span, VAF), sweeps and a step loop.

Every call goes to the Rust library the ``vbi`` command line uses, and returns the document
that ``vbi ... --json`` prints, as a dict with numpy arrays where the document has matrices or
time histories. Errors are :class:`InputError` (bad input, exit 2 of ``vbi``),
:class:`NumericalError` (exit 3) and :class:`OutputError` (exit 1), carrying the command
line's message.
"""

import csv
import json
import os
import tempfile
import warnings

import numpy as np

from . import _core
from ._core import InputError, NumericalError, OutputError

__all__ = [
    "vehicle_matrices",
    "run",
    "sweep",
    "Crossing",
    "InputError",
    "NumericalError",
    "OutputError",
]


def _plain(value):
    """numpy values as JSON has them: an array as a (nested) list, a numpy scalar as the
    Python number, so that an array stands wherever a list of numbers does."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} has no JSON form")


def _not_finite(value, path=""):
    """The place (`field`, `field[2]`, `field.sub`) and value of the first NaN or infinity in
    a document of dicts, lists, arrays and numbers, or None: JSON has no form for them, and the
    message should say where the user put one."""
    if isinstance(value, dict):
        items = ((f"{path}.{k}" if path else str(k), v) for k, v in value.items())
    elif isinstance(value, (list, tuple, np.ndarray)):
        items = ((f"{path}[{i}]", v) for i, v in enumerate(value))
    else:
        try:
            x = float(value)
        except (TypeError, ValueError):
            return None
        return None if np.isfinite(x) else (path, x)
    for p, v in items:
        found = _not_finite(v, p)
        if found:
            return found
    return None


def _source(value, what):
    """A dict as JSON text, or a path to a RON file: the keywords of the Rust side."""
    if isinstance(value, dict):
        try:
            return {"json": json.dumps(value, allow_nan=False, default=_plain)}
        except (TypeError, ValueError) as e:  # NaN, infinity, a value JSON has no form for
            found = _not_finite(value)
            if found:
                place, x = found
                raise InputError(f"{what} field `{place}`: must be finite, got {x}") from None
            raise InputError(f"{what}: {e}") from None
    if isinstance(value, (str, os.PathLike)):
        return {"path": os.fspath(value)}
    raise TypeError(f"{what} must be a dict of its fields or a path to a RON file, "
                    f"not {type(value).__name__}")


# The scenario fields that name a CSV table `x_m,elevation_m`; `run` and `Crossing` also take
# the table itself, as an array of (x, elevation) rows.
_TABLE_FIELDS = ("hog_csv", "profile_csv")


def _table_csv(value, field):
    """The CSV text of a table given as an array (rows of x_m, elevation_m), checked as the
    library checks a table's file, with messages that name the field."""
    where = f"scenario field `{field}`"
    try:
        t = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as e:
        raise InputError(f"{where}: {e}") from None
    if t.ndim != 2 or t.shape[1] != 2 or t.shape[0] < 2:
        raise InputError(f"{where}: a table needs at least two rows of (x_m, elevation_m), "
                         f"not an array of shape {t.shape}")
    bad = np.flatnonzero(~np.isfinite(t).all(axis=1))
    if bad.size:
        raise InputError(f"{where}: row {bad[0] + 1} is not finite")
    back = np.flatnonzero(np.diff(t[:, 0]) <= 0)
    if back.size:
        raise InputError(f"{where}: x must increase strictly (row {back[0] + 2})")
    # repr: the shortest text that reads back to the same float, so the file is exact.
    return "x_m,elevation_m\n" + "".join(f"{x!r},{y!r}\n" for x, y in t.tolist())


class _Tables:
    """A scenario whose tables are given as arrays, with each written to a CSV file of its
    own for the call (the library reads tables from files) and removed afterwards; `given`
    keeps the arrays, to put back where the result names the temporary file."""

    def __init__(self, scenario):
        self.scenario = scenario
        self.given = {}
        self._dir = None

    def __enter__(self):
        s = self.scenario
        if not isinstance(s, dict):
            return s
        arrays = {f: s[f] for f in _TABLE_FIELDS
                  if s.get(f) is not None and not isinstance(s[f], (str, os.PathLike))}
        if not arrays:
            return s
        self._dir = tempfile.TemporaryDirectory(prefix="kane-vbi-")
        s = dict(s)
        for field, value in arrays.items():
            path = os.path.join(self._dir.name, f"{field}.csv")
            with open(path, "w") as f:
                f.write(_table_csv(value, field))
            s[field] = path
            self.given[field] = np.asarray(value, dtype=float)
        return s

    def __exit__(self, *exc):
        if self._dir is not None:
            self._dir.cleanup()

    def restore(self, scenario):
        """The scenario of a result with the arrays in place of the temporary files."""
        for field, table in self.given.items():
            scenario[field] = table.tolist()
        return scenario


def vehicle_matrices(name_or_path, static_loads=None):
    """The linear model of a built-in vehicle or a RON description, as
    ``vbi vehicle matrices NAME --json`` prints it: ``mass``, ``damping`` and ``stiffness`` as
    n x n arrays, each tyre's ``coupling`` as an array. ``static_loads`` overrides the
    vehicle's own choice: ``"given"`` or ``"equilibrium"``."""
    v = json.loads(_core.vehicle_matrices(os.fspath(name_or_path), static_loads))
    for key in ("mass", "damping", "stiffness"):
        v[key] = np.array(v[key], dtype=float)
    for t in v["tyres"]:
        t["coupling"] = np.array(t["coupling"], dtype=float)
    return v


def _warn(doc):
    for w in doc.get("warnings", []):
        warnings.warn(f"{w['subject']}: {w['message']}", RuntimeWarning, stacklevel=3)


def _observed(observer):
    """The callback the Rust side calls: the event with its numbers as numpy arrays."""
    def call(event):
        if event["event"] == "sample":
            for key in ("moment", "deflection", "acceleration", "tyre_forces", "vehicle",
                        "sections"):
                event[key] = np.array(event[key], dtype=float)
        observer(event)
    return call


def run(scenario=None, history=False, observer=None, load_sharing=False):
    """One crossing as ``vbi run --json`` runs it: ``scenario`` is a dict of scenario fields
    (missing ones take the defaults of ``vbi run``; unknown ones are refused) or a path to a
    RON scenario file; ``None`` runs the default scenario. Numbers and lists of numbers may be
    numpy values and arrays; ``hog_csv`` and ``profile_csv`` may be a table itself, an array of
    ``(x_m, elevation_m)`` rows, which the result's ``scenario`` then holds (as a list of
    rows) in place of a file. Returns the dict of ``vbi run --json`` (docs/json.md); its
    warnings are also issued as ``RuntimeWarning``.

    With ``history=True`` the dict also has ``"history"``: ``t_s`` (steps + 1 instants),
    ``moment_nm``, ``deflection_m``, ``acceleration_ms2`` (spans x instants), ``tyre_force_n``
    (tyres x instants), ``vehicle`` (vehicle DOFs x instants), and the ``tyres`` and ``dofs``
    names, as in the CSV of ``vbi run --history``; with ``sections_m`` also ``sections``
    (columns x instants: per section its moment, shear, deflection and acceleration, then per
    support its reaction) and their CSV names in ``section_columns``.

    ``observer``, a callable, watches the crossing as it runs, with one dict per event:
    ``{"event": "begin", "spans", "tyres", "dofs", "sections"}`` when a recorded run starts (again when
    the time-step check repeats it at a finer step: the samples after the last ``begin`` are
    those of the result), ``{"event": "sample", "time", "moment", "deflection",
    "acceleration", "tyre_forces", "vehicle", "sections"}`` for every instant of it (midspan
    values per span, forces per tyre, vehicle DOFs, the sections' and reactions' columns, as
    arrays) and ``{"event": "progress", "step",
    "steps"}`` now and then during every run, the compared run of the check too. An exception
    it raises ends the run and propagates from ``run``.

    With ``load_sharing=True`` the dict also has ``"load_sharing"``, as
    ``vbi run --load-sharing --json`` prints it: per axle group of the vehicle (a walking beam,
    or a unit's axles of one role) its ``name``, ``axles``, each axle's load-sharing
    coefficient ``lsc`` and its largest dynamic coefficient ``peak_dlsc`` over the run. One
    vehicle only: a scenario with ``traffic`` or ``platoon`` is refused."""
    tables = _Tables({} if scenario is None else scenario)
    with tables as s:
        text, h = _core.run(history=history, load_sharing=load_sharing,
                            observer=None if observer is None else _observed(observer),
                            **_source(s, "scenario"))
    doc = json.loads(text)
    tables.restore(doc["scenario"])
    if h is not None:
        t, m, y, a, f, q, tyres, dofs, sec, sec_names = h
        doc["history"] = {
            "t_s": np.array(t),
            "moment_nm": np.array(m).reshape(len(m), len(t)),
            "deflection_m": np.array(y).reshape(len(y), len(t)),
            "acceleration_ms2": np.array(a).reshape(len(a), len(t)),
            "tyre_force_n": np.array(f).reshape(len(f), len(t)),
            "vehicle": np.array(q).reshape(len(q), len(t)),
            "tyres": tyres,
            "dofs": dofs,
        }
        if sec_names:
            doc["history"]["sections"] = np.array(sec).reshape(len(sec), len(t))
            doc["history"]["section_columns"] = sec_names
    _warn(doc)
    return doc


def _number(text):
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def sweep(study, out, threads=None, keep_going=False):
    """A parametric study as ``vbi sweep --study FILE --out OUT`` runs it: ``study`` is a dict
    of study fields (``base`` scenario and axes, docs/studies.md) or a path to a RON study.
    The rows go to the CSV ``out`` with the command line's file rules (an existing file of the
    same study is resumed; another study's is refused); returns ``(rows, report)``, the rows
    of the file as dicts (numbers converted) and what the sweep did. Cases on which a tyre
    lifted off (their rows name the tyres in ``lift_off``; ``report["lifted_cases"]`` counts
    them) are also told as a ``RuntimeWarning``, as ``vbi sweep`` tells them on stderr, and so
    are cases whose step check (``"check_step": True``) failed."""
    report = json.loads(_core.run_sweep(os.fspath(out), threads=threads,
                                        keep_going=keep_going, **_source(study, "study")))
    for w in report["warnings"]:
        warnings.warn(f"{os.fspath(out)}: {w}", RuntimeWarning, stacklevel=2)
    if report["lifted_cases"]:
        warnings.warn(
            f"{os.fspath(out)}: on {report['lifted_cases']} case(s) a tyre lifted off the road "
            "(column `lift_off` names the tyres): the linear model held it glued, so their "
            "DAFs are not those of a real vehicle", RuntimeWarning, stacklevel=2)
    if report["step_failed_cases"]:
        warnings.warn(
            f"{os.fspath(out)}: on {report['step_failed_cases']} case(s) the step check moved a "
            "span's DAF beyond its tolerance (column `step_daf_change`): the step is too "
            "coarse for them", RuntimeWarning, stacklevel=2)
    with open(out, newline="") as f:
        rows = [{k: _number(v) for k, v in row.items()}
                for row in csv.DictReader(f)]
    return rows, report


class Crossing:
    """A scenario's coupled vehicle-bridge system with its Newmark stepper, for a time loop of
    your own: ``step()`` advances one step, ``state()`` reads the state between steps.

    >>> c = Crossing({"vehicle": "rigid-2", "spans": 1})   # doctest: +SKIP
    >>> while c.state()["step"] < c.steps:                 # doctest: +SKIP
    ...     c.step()
    """

    def __init__(self, scenario=None):
        with _Tables({} if scenario is None else scenario) as s:
            self._c = _core.Crossing(**_source(s, "scenario"))

    @property
    def dt(self):
        """Time step, s (the scenario's ``dt_s``, else the default step, unchecked)."""
        return self._c.dt

    @property
    def steps(self):
        """Steps until the last tyre has left the viaduct."""
        return self._c.steps

    @property
    def dofs(self):
        """Vehicle DOF names: the first entries of ``u``, ``v`` and ``a``."""
        return self._c.dofs

    @property
    def tyres(self):
        """Tyre (axle) names, front to rear."""
        return self._c.tyres

    @property
    def spans(self):
        """Number of spans."""
        return self._c.spans

    def step(self):
        """Advance one time step; :class:`NumericalError` if the solution diverges."""
        self._c.step()

    def state(self):
        """The state now: ``time``, ``step``, ``u``, ``v``, ``a`` (vehicle DOFs, then the
        modal coordinates of every span), ``tyre_forces`` (on the deck, N, compression
        positive), ``tyre_x`` (m), ``tyre_span`` (0-based span or None), ``span_active``, and
        per span the midspan ``moment`` (N m), ``deflection`` (m, upward) and
        ``acceleration`` (m/s^2), as arrays."""
        s = self._c.state()
        for key in ("u", "v", "a", "tyre_forces", "tyre_x", "moment", "deflection",
                    "acceleration"):
            s[key] = np.array(s[key], dtype=float)
        s["span_active"] = np.array(s["span_active"], dtype=bool)
        return s

    def static_peaks(self):
        """Per span, the largest static midspan moment (N m) and deflection (m) as the vehicle
        crosses it: the denominators of its DAFs, as an array spans x 2."""
        return np.array(self._c.static_peaks(), dtype=float).reshape(self.spans, 2)
