"""Study files (TOML) and their expansion into cases.

A study file has these tables (all but [study] optional; see
validation/studies/*.toml for complete examples):

  [study]        name, description, stop_time [s], output_interval [s],
                 metrics_from [s] (start of the metric window, default 0),
                 metrics = [...] (names from sweep.metrics.METRICS; default all)
  [fixed]        start values shared by every case, e.g. "mre.parameterSet" = "optimized"
  [grid]         swept parameters; the cases are the Cartesian product. A value is
                 a list, or {values = [...]}, {linspace = [lo, hi, n]},
                 {geomspace = [lo, hi, n]}
  [monte_carlo]  samples = N, seed = S, and [monte_carlo.parameters] with
                 distributions {uniform = [lo, hi]}, {loguniform = [lo, hi]},
                 {normal = [mean, sd]} (optional clip = [lo, hi]),
                 {choice = [...]}. The N samples multiply the grid.
  [[variant]]    configurations compared on the same grid/samples, e.g. a
                 "bolted" variant and an "mre" variant that also sweeps current.
                 Keys: name, plus fixed values and/or swept lists like [grid].
  [outputs]      keep = [...] FMU outputs whose time series are stored per case
                 (Parquet list columns "ts:<name>" plus "ts:time"),
                 keep_interval [s] (sampling of the stored series, default
                 output_interval)
  [[plot]]       figures, see sweep.plots

Parameter names are FMU variable names (quote dotted ones: "road.wavelength" =
[...]; an unquoted road.wavelength is read as the nested table it means in TOML
and flattened back), plus `speed_kmh` (sets `speed` = speed_kmh / 3.6 m/s).
Enumerations take their item names or numbers (mount = "bolted" or 1). Values
are not range-checked here: the FMU checks them, and a refused value is a
failed case with the FMU's message.

Every case gets a stable id: the first 16 hex digits of the SHA-256 of the
canonical JSON of its FMU start values and of everything else that changes its
row (stop time, output interval, metric window, metric list, kept outputs,
FORMAT_VERSION). The same case in a later run, or in another study, has the
same id; that is what --resume keys on.
"""

import hashlib
import itertools
import json
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import FORMAT_VERSION
from .metrics import DEFAULT_METRICS, METRICS, needed_outputs

#: Parameters that are not FMU variables: name -> (FMU variable, conversion).
ALIASES = {
    "speed_kmh": ("speed", lambda v: v / 3.6),
}
GRID_SPECS = ("values", "linspace", "geomspace")
DISTRIBUTIONS = ("uniform", "loguniform", "normal", "choice")
PLOT_KINDS = ("heatmap", "pareto", "scatter")
#: Result columns that are not parameters or metrics.
RESERVED_COLUMNS = (
    "case_id",
    "variant",
    "f_road_hz",
    "start_values",
    "status",
    "error",
    "fmu_log",
    "fmu_sha256",
    "run_worker",
    "run_wall_s",
)


class StudyError(ValueError):
    """A study file that cannot be run (the message says why)."""


@dataclass(frozen=True)
class Case:
    """One simulation of a study.

    params: the study's parameters of this case (names and values as in the
    study file); start_values: what is set in the FMU (FMU names, canonical
    types); derived: quantities computed from them (f_road_hz, the
    excitation frequency speed / road.wavelength; NaN on the ISO 8608 road and the bump)."""

    case_id: str
    variant: str
    params: dict
    start_values: dict
    derived: dict

    def to_dict(self) -> dict:
        return {
            "case_id": self.case_id,
            "variant": self.variant,
            "params": dict(self.params),
            "start_values": dict(self.start_values),
            "derived": dict(self.derived),
        }


@dataclass
class Study:
    name: str
    description: str = ""
    stop_time: float = 20.0
    output_interval: float = 1e-3
    metrics_from: float = 0.0
    metrics: tuple = DEFAULT_METRICS
    keep: tuple = ()
    keep_interval: float | None = None
    fixed: dict = field(default_factory=dict)
    grid: dict = field(default_factory=dict)
    monte_carlo: dict | None = None
    variants: list = field(default_factory=list)
    plots: list = field(default_factory=list)
    source: Path | None = None
    text: str = ""

    # ------------------------------------------------------------------
    def settings(self) -> dict:
        """What a worker needs besides the case (plain, picklable)."""
        return {
            "stop_time": self.stop_time,
            "output_interval": self.output_interval,
            "metrics_from": self.metrics_from,
            "metrics": list(self.metrics),
            "keep": list(self.keep),
            "keep_interval": self.keep_interval,
            "outputs": needed_outputs(self.metrics)
            + [k for k in self.keep if k not in needed_outputs(self.metrics)],
        }

    def parameter_names(self) -> list[str]:
        """Every parameter column of the results, in study order."""
        names = list(self.fixed) + list(self.grid)
        if self.monte_carlo:
            names += list(self.monte_carlo["parameters"])
        for v in self.variants:
            names += list(v["fixed"]) + list(v["grid"])
        return list(dict.fromkeys(names))

    def cases(self, model_description) -> list[Case]:
        """All cases: grid points x Monte-Carlo samples x variant points, in
        that nesting (so the variants of one road condition are adjacent)."""
        variables = {v.name: v for v in model_description.modelVariables}
        enums = {
            t.name: {i.name: int(i.value) for i in t.items}
            for t in model_description.typeDefinitions
            if t.type == "Enumeration"
        }
        for name in self.parameter_names():
            _fmu_variable(name, variables)
        for name in self.keep:
            if name not in variables:
                raise StudyError(f"[outputs] keep: {name!r} is not a variable of the FMU")

        grid_points = _product(self.grid)
        samples = _monte_carlo_samples(self.monte_carlo) if self.monte_carlo else [{}]
        variants = self.variants or [{"name": "", "fixed": {}, "grid": {}}]
        settings = self._id_settings()
        out, seen = [], {}
        for gp in grid_points:
            for mc in samples:
                for var in variants:
                    for vp in _product(var["grid"]):
                        params = {**self.fixed, **gp, **mc, **var["fixed"], **vp}
                        sv = resolve(params, variables, enums)
                        cid = case_id(sv, settings)
                        if cid in seen:
                            raise StudyError(
                                f"two cases set the same start values {sv} "
                                f"({seen[cid]} and {params}); remove the duplicate"
                            )
                        seen[cid] = params
                        out.append(Case(cid, var["name"], params, sv, _derived(sv, variables)))
        return out

    def _id_settings(self) -> dict:
        return {
            "v": FORMAT_VERSION,
            "stop_time": float(self.stop_time),
            "output_interval": float(self.output_interval),
            "metrics_from": float(self.metrics_from),
            "metrics": list(self.metrics),
            "keep": list(self.keep),
            "keep_interval": None if self.keep_interval is None else float(self.keep_interval),
        }


# ----------------------------------------------------------------------
# Loading
# ----------------------------------------------------------------------


def load(path) -> Study:
    """Read and check a study file."""
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise StudyError(f"{path}: {e}") from None
    study = from_dict(data, default_name=path.stem)
    study.source, study.text = path, text
    return study


def from_dict(data: dict, default_name: str = "study") -> Study:
    """A Study from the parsed TOML (also handy in tests)."""
    known = {"study", "fixed", "grid", "monte_carlo", "variant", "outputs", "plot"}
    unknown = set(data) - known
    if unknown:
        raise StudyError(f"unknown table(s) {sorted(unknown)}; expected {sorted(known)}")
    head = dict(data.get("study", {}))
    s = Study(name=str(head.pop("name", default_name)))
    s.description = str(head.pop("description", ""))
    s.stop_time = _positive(head.pop("stop_time", 20.0), "study.stop_time")
    s.output_interval = _positive(head.pop("output_interval", 1e-3), "study.output_interval")
    s.metrics_from = float(head.pop("metrics_from", 0.0))
    s.metrics = tuple(head.pop("metrics", DEFAULT_METRICS))
    if head:
        raise StudyError(f"[study]: unknown key(s) {sorted(head)}")
    if not 0 <= s.metrics_from < s.stop_time:
        raise StudyError("study.metrics_from must be in [0, stop_time)")
    if (s.stop_time - s.metrics_from) / s.output_interval < 8:
        raise StudyError("the metric window holds fewer than 8 output samples")
    for m in s.metrics:
        if m not in METRICS:
            raise StudyError(f"unknown metric {m!r}; choose from {', '.join(METRICS)}")
    if "rms_a_mid" in s.metrics and s.output_interval > 0.01:
        raise StudyError("metric rms_a_mid (10-50 Hz) needs output_interval <= 0.01 s")
    if not s.name or any(c in s.name for c in "/\\") or s.name.startswith("."):
        raise StudyError(f"study.name {s.name!r} must be a plain file name")

    s.fixed = _flatten(data.get("fixed", {}))
    for k, v in s.fixed.items():
        if isinstance(v, (list, dict)):
            raise StudyError(f"[fixed] {k}: a fixed value must be a single value")
    s.grid = {k: _axis(k, v) for k, v in _flatten(data.get("grid", {})).items()}

    if "monte_carlo" in data:
        mc = dict(data["monte_carlo"])
        params = _flatten(mc.pop("parameters", {}))
        try:
            n = int(mc.pop("samples"))
            seed = int(mc.pop("seed"))
        except KeyError as e:
            raise StudyError(f"[monte_carlo] needs {e.args[0]!r}") from None
        if mc:
            raise StudyError(f"[monte_carlo]: unknown key(s) {sorted(mc)}")
        if n < 1 or not params:
            raise StudyError("[monte_carlo] needs samples >= 1 and [monte_carlo.parameters]")
        s.monte_carlo = {
            "samples": n,
            "seed": seed,
            "parameters": {k: _distribution(k, v) for k, v in params.items()},
        }

    for i, var in enumerate(data.get("variant", [])):
        var = _flatten(dict(var))
        name = str(var.pop("name", f"variant{i + 1}"))
        var.pop("description", None)
        fixed, grid = {}, {}
        for k, v in var.items():
            if isinstance(v, list) or (isinstance(v, dict) and set(v) & set(GRID_SPECS)):
                grid[k] = _axis(k, v)
            else:
                fixed[k] = v
        s.variants.append({"name": name, "fixed": fixed, "grid": grid})
    if len({v["name"] for v in s.variants}) != len(s.variants):
        raise StudyError("variant names must be distinct")

    # A parameter may be given in one place only.
    places = [
        ("fixed", s.fixed),
        ("grid", s.grid),
        ("monte_carlo", s.monte_carlo["parameters"] if s.monte_carlo else {}),
    ]
    owner = {}
    for where, names in places:
        for n in names:
            if n in owner:
                raise StudyError(f"parameter {n!r} is given in both [{owner[n]}] and [{where}]")
            owner[n] = where
    for v in s.variants:
        for n in list(v["fixed"]) + list(v["grid"]):
            if n in owner:
                raise StudyError(f"parameter {n!r} is given in [{owner[n]}] and in variant {v['name']!r}")
    all_names = set(owner) | {n for v in s.variants for n in list(v["fixed"]) + list(v["grid"])}
    for n in all_names:
        if n in RESERVED_COLUMNS or n in METRICS or n.startswith("ts:"):
            raise StudyError(f"parameter name {n!r} clashes with a result column")
    if "speed" in all_names and "speed_kmh" in all_names:
        raise StudyError("give either speed (m/s) or speed_kmh, not both")

    outs = dict(data.get("outputs", {}))
    s.keep = tuple(outs.pop("keep", ()))
    ki = outs.pop("keep_interval", None)
    s.keep_interval = None if ki is None else _positive(ki, "outputs.keep_interval")
    if outs:
        raise StudyError(f"[outputs]: unknown key(s) {sorted(outs)}")

    for i, p in enumerate(data.get("plot", [])):
        p = dict(p)
        if p.get("kind") not in PLOT_KINDS:
            raise StudyError(f"plot {i + 1}: kind must be one of {', '.join(PLOT_KINDS)}")
        s.plots.append(p)
    return s


def _positive(v, what) -> float:
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise StudyError(f"{what} must be a number") from None
    if not (x > 0 and math.isfinite(x)):
        raise StudyError(f"{what} must be a positive number")
    return x


def _flatten(d: dict, prefix: str = "") -> dict:
    """{"road": {"wavelength": [...]}} -> {"road.wavelength": [...]}; a dict that
    is a grid spec or a distribution is a value, not a nesting level."""
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and not (set(v) & (set(GRID_SPECS) | set(DISTRIBUTIONS))):
            out.update(_flatten(v, key + "."))
        else:
            out[key] = v
    return out


def _axis(name, v) -> list:
    """The values of one swept parameter."""
    if isinstance(v, list):
        vals = v
    elif isinstance(v, dict):
        spec = set(v) & set(GRID_SPECS)
        if len(spec) != 1 or set(v) - spec:
            raise StudyError(f"{name}: give one of {', '.join(GRID_SPECS)}")
        kind = spec.pop()
        arg = v[kind]
        if kind == "values":
            vals = list(arg)
        else:
            if not (isinstance(arg, list) and len(arg) == 3):
                raise StudyError(f"{name}: {kind} = [low, high, count]")
            lo, hi, n = float(arg[0]), float(arg[1]), int(arg[2])
            if n < 1 or (kind == "geomspace" and (lo <= 0 or hi <= 0)):
                raise StudyError(f"{name}: bad {kind} {arg}")
            fn = np.linspace if kind == "linspace" else np.geomspace
            vals = [float(x) for x in fn(lo, hi, n)]
    else:
        vals = [v]
    if not vals:
        raise StudyError(f"{name}: no values")
    if len({json.dumps(x) for x in vals}) != len(vals):
        raise StudyError(f"{name}: repeated values {vals}")
    return vals


def _distribution(name, v) -> dict:
    if not isinstance(v, dict):
        raise StudyError(f"[monte_carlo.parameters] {name}: give a distribution, e.g. {{uniform = [0, 2]}}")
    kinds = set(v) & set(DISTRIBUTIONS)
    if len(kinds) != 1 or set(v) - kinds - {"clip"}:
        raise StudyError(f"{name}: give one of {', '.join(DISTRIBUTIONS)} (normal may add clip)")
    kind = kinds.pop()
    arg = v[kind]
    if kind == "choice":
        if not isinstance(arg, list) or not arg:
            raise StudyError(f"{name}: choice = [values...]")
    elif not (isinstance(arg, list) and len(arg) == 2):
        raise StudyError(f"{name}: {kind} = [a, b]")
    if kind == "loguniform" and not (arg[0] > 0 and arg[1] > 0):
        raise StudyError(f"{name}: loguniform bounds must be positive")
    out = {"kind": kind, "args": list(arg)}
    if "clip" in v:
        if kind != "normal":
            raise StudyError(f"{name}: clip applies to normal only")
        out["clip"] = [float(c) for c in v["clip"]]
    return out


# ----------------------------------------------------------------------
# Expansion
# ----------------------------------------------------------------------


def _product(axes: dict) -> list[dict]:
    names = list(axes)
    return [dict(zip(names, combo)) for combo in itertools.product(*(axes[n] for n in names))]


def _monte_carlo_samples(mc: dict) -> list[dict]:
    """The samples, drawn with numpy's PCG64 seeded by `seed`, one
    parameter after the other in name order (so adding a parameter does not
    change how the others are drawn only if it sorts after them)."""
    rng = np.random.default_rng(mc["seed"])
    n = mc["samples"]
    cols = {}
    for name in sorted(mc["parameters"]):
        d = mc["parameters"][name]
        a = d["args"]
        if d["kind"] == "uniform":
            x = rng.uniform(float(a[0]), float(a[1]), n)
        elif d["kind"] == "loguniform":
            x = np.exp(rng.uniform(math.log(float(a[0])), math.log(float(a[1])), n))
        elif d["kind"] == "normal":
            x = rng.normal(float(a[0]), float(a[1]), n)
            if "clip" in d:
                x = np.clip(x, d["clip"][0], d["clip"][1])
        else:
            idx = rng.integers(0, len(a), n)
            cols[name] = [a[i] for i in idx]
            continue
        cols[name] = [float(v) for v in x]
    order = list(mc["parameters"])
    return [{k: cols[k][i] for k in order} for i in range(n)]


def _fmu_variable(name, variables):
    target = ALIASES[name][0] if name in ALIASES else name
    v = variables.get(target)
    if v is None:
        raise StudyError(
            f"unknown parameter {name!r}: not a variable of the FMU "
            f"(nor one of the aliases {', '.join(ALIASES)})"
        )
    if v.causality not in ("parameter", "input"):
        raise StudyError(f"{name!r} is not settable (causality {v.causality})")
    return v


def resolve(params: dict, variables: dict, enums: dict) -> dict:
    """The FMU start values of a case: aliases applied, values in the FMU
    variable's type (Real -> float, Integer/Enumeration -> int, Boolean -> bool)."""
    out = {}
    for name, value in params.items():
        v = _fmu_variable(name, variables)
        if isinstance(value, bool) and v.type != "Boolean":
            raise StudyError(f"{name}: {value!r} is not a number")
        if v.type == "Real":
            if not isinstance(value, (int, float)):
                raise StudyError(f"{name}: {value!r} is not a number")
            x = float(value)
            if name in ALIASES:
                x = float(ALIASES[name][1](x))
        elif v.type == "Enumeration":
            items = enums.get(v.declaredType.name, {})
            if isinstance(value, str):
                if value not in items:
                    raise StudyError(f"{name}: {value!r} is not one of {', '.join(items)}")
                x = items[value]
            elif isinstance(value, int) or (isinstance(value, float) and value.is_integer()):
                x = int(value)
            else:
                raise StudyError(f"{name}: {value!r} is not an item of {v.declaredType.name}")
        elif v.type == "Integer":
            if not (isinstance(value, int) or (isinstance(value, float) and value.is_integer())):
                raise StudyError(f"{name}: {value!r} is not an integer")
            x = int(value)
        elif v.type == "Boolean":
            x = bool(value)
        else:
            raise StudyError(f"{name}: variables of type {v.type} cannot be swept")
        out[v.name] = x
    return dict(sorted(out.items()))


def case_id(start_values: dict, settings: dict) -> str:
    blob = json.dumps(
        {"start_values": start_values, **settings}, sort_keys=True, separators=(",", ":"), allow_nan=True
    )
    return hashlib.sha256(blob.encode("utf-8")).hexdigest()[:16]


def _derived(sv: dict, variables: dict) -> dict:
    def value(name):
        if name in sv:
            return float(sv[name])
        return float(variables[name].start)

    speed, lam = value("speed"), value("road.wavelength")
    # Only the sine (road.profile = 1) has one excitation frequency.
    sine = "road.profile" not in variables or value("road.profile") == 1
    return {"f_road_hz": speed / lam if lam > 0 and sine else math.nan}
