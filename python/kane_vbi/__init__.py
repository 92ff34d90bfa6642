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


def _source(value, what):
    """A dict as JSON text, or a path to a RON file: the keywords of the Rust side."""
    if isinstance(value, dict):
        try:
            return {"json": json.dumps(value, allow_nan=False)}
        except (TypeError, ValueError) as e:  # NaN, infinity, a value JSON has no form for
            raise InputError(f"{what}: {e}") from None
    if isinstance(value, (str, os.PathLike)):
        return {"path": os.fspath(value)}
    raise TypeError(f"{what} must be a dict of its fields or a path to a RON file, "
                    f"not {type(value).__name__}")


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


def run(scenario=None, history=False):
    """One crossing as ``vbi run --json`` runs it: ``scenario`` is a dict of scenario fields
    (missing ones take the defaults of ``vbi run``; unknown ones are refused) or a path to a
    RON scenario file; ``None`` runs the default scenario. Returns the dict of
    ``vbi run --json`` (docs/json.md); its warnings are also issued as ``RuntimeWarning``.

    With ``history=True`` the dict also has ``"history"``: ``t_s`` (steps + 1 instants),
    ``moment_nm``, ``deflection_m``, ``acceleration_ms2`` (spans x instants), ``tyre_force_n``
    (tyres x instants), ``vehicle`` (vehicle DOFs x instants), and the ``tyres`` and ``dofs``
    names, as in the CSV of ``vbi run --history``."""
    text, h = _core.run(history=history, **_source({} if scenario is None else scenario,
                                                   "scenario"))
    doc = json.loads(text)
    if h is not None:
        t, m, y, a, f, q, tyres, dofs = h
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
    of the file as dicts (numbers converted) and what the sweep did."""
    report = json.loads(_core.run_sweep(os.fspath(out), threads=threads,
                                        keep_going=keep_going, **_source(study, "study")))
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
        self._c = _core.Crossing(**_source({} if scenario is None else scenario, "scenario"))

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
