"""Figures of a sweep, drawn from its Parquet rows (matplotlib, Agg backend).

A study's [[plot]] tables (all keys but `kind` optional unless marked *):

  kind = "heatmap"   a metric over two swept parameters
      metric*, x*, y*    metric column and the two parameters (categorical axes:
                         one cell per value, so log-spaced values are even)
      facet              a parameter: one panel per value
      where              {param = value or [values]}: rows to use
      baseline           {param = value}: the reference rows (e.g. {variant = "bolted"});
                         each cell then shows metric / reference metric of the row
                         with the same `match` parameters
      match              parameters a row and its reference share (default: the
                         study's [grid] and Monte-Carlo parameters)
      scale              with a baseline: "db" (20 log10 ratio, default), "ratio",
                         "percent" (100 (ratio - 1))
      annotate           write the value in each cell (default true up to 16 x 16)
      title, file, columns (panels per row)

  kind = "pareto"    trade-off of two metrics, both to be minimised
      x*, y*             metric columns
      color              parameter (or column) that colours the points
      group_by           [params]: one point per group (e.g. per configuration),
                         its x and y aggregated over the group's rows with
      aggregate          ["mean" | "max" | "min" | "median" for x, ... for y]
      where, title, file, log_x, log_y
      The non-dominated points (no other point is lower in both) are joined by
      a line and listed in the legend; when a cell of several rows has the same
      parameters they are separate points.

  kind = "scatter"   a metric against any column (e.g. f_road_hz)
      x*, y*, color, where, baseline, match, scale, log_x, log_y, title, file

Cells or points of failed cases are left out (a heatmap cell stays blank).
When several rows fall into one heatmap cell (parameters not on the axes
vary) the cell shows their mean and the title says so.
"""

import math
from pathlib import Path

import numpy as np

from .metrics import METRICS


def _rows(table):
    names = [n for n in table.column_names if not n.startswith("ts:")]
    return table.select(names).to_pylist()


def _same(a, b) -> bool:
    if (
        isinstance(a, (int, float))
        and isinstance(b, (int, float))
        and not isinstance(a, bool)
        and not isinstance(b, bool)
    ):
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=0.0) or a == b
    return a == b


def _matches(row, where: dict | None) -> bool:
    for k, v in (where or {}).items():
        vals = v if isinstance(v, list) else [v]
        if not any(_same(row.get(k), x) for x in vals):
            return False
    return True


def _key(v):
    """Canonical, hashable form of a parameter value."""
    if isinstance(v, float) and v.is_integer():
        return int(v)
    if isinstance(v, float):
        return float(f"{v:.12g}")
    return v


def _label(v) -> str:
    if isinstance(v, float):
        return f"{v:.3g}"
    return "-" if v is None else str(v)


#: Units of the usual swept parameters and derived columns, for axis labels.
PARAM_UNITS = {
    "speed_kmh": "km/h",
    "speed": "m/s",
    "road.wavelength": "m",
    "road.amplitude": "m",
    "current": "A",
    "f_road_hz": "Hz",
}


def _unit(name) -> str:
    m = METRICS.get(name)
    u = m.unit if m else PARAM_UNITS.get(name)
    return f" [{u}]" if u else ""


def default_match(study) -> list[str]:
    names = list(study.grid)
    if study.monte_carlo:
        names += list(study.monte_carlo["parameters"])
    return names


def _with_baseline(rows, spec, study, metric):
    """Rows with the plotted value in '_value' (metric, or metric relative to
    the baseline), and the axis label."""
    ok = [r for r in rows if r.get("status") == "ok" and r.get(metric) is not None]
    base_spec = spec.get("baseline")
    if not base_spec:
        sel = [dict(r, _value=float(r[metric])) for r in ok if _matches(r, spec.get("where"))]
        return sel, f"{metric}{_unit(metric)}"
    match = spec.get("match") or default_match(study)
    ref = {}
    for r in ok:
        if _matches(r, base_spec):
            ref.setdefault(tuple(_key(r.get(k)) for k in match), []).append(float(r[metric]))
    scale = spec.get("scale", "db")
    base_txt = ", ".join(str(v) if k == "variant" else f"{k} = {v}" for k, v in base_spec.items())
    out = []
    for r in ok:
        if _matches(r, base_spec) or not _matches(r, spec.get("where")):
            continue
        b = ref.get(tuple(_key(r.get(k)) for k in match))
        if not b:
            continue
        b = float(np.mean(b))
        v = float(r[metric])
        ratio = v / b if b != 0 else math.nan
        if scale == "db":
            val = 20 * math.log10(ratio) if ratio > 0 else math.nan
        elif scale == "percent":
            val = 100 * (ratio - 1)
        else:
            val = ratio
        out.append(dict(r, _value=val))
    label = {
        "db": f"{metric} relative to {base_txt} [dB]",
        "percent": f"{metric} change relative to {base_txt} [%]",
        "ratio": f"{metric} / ({metric} at {base_txt})",
    }.get(scale, metric)
    return out, label


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def heatmap(table, spec, path, study):
    plt = _plt()
    from matplotlib.colors import TwoSlopeNorm

    metric, xn, yn, facet = spec["metric"], spec["x"], spec["y"], spec.get("facet")
    rows, clabel = _with_baseline(_rows(table), spec, study, metric)
    if not rows:
        raise ValueError(f"heatmap of {metric}: no successful rows to plot")
    facets = sorted({_key(r.get(facet)) for r in rows}, key=_sort_key) if facet else [None]
    xs = sorted({_key(r.get(xn)) for r in rows}, key=_sort_key)
    ys = sorted({_key(r.get(yn)) for r in rows}, key=_sort_key)
    grids, most = [], 1
    for fv in facets:
        cells = {}
        for r in rows:
            if facet and _key(r.get(facet)) != fv:
                continue
            cells.setdefault((_key(r.get(xn)), _key(r.get(yn))), []).append(r["_value"])
        z = np.full((len(ys), len(xs)), np.nan)
        for (xv, yv), vals in cells.items():
            z[ys.index(yv), xs.index(xv)] = float(np.nanmean(vals)) if vals else np.nan
            most = max(most, len(vals))
        grids.append(z)
    finite = np.concatenate([g[np.isfinite(g)] for g in grids]) if grids else np.array([])
    if spec.get("baseline") and finite.size:
        lim = float(np.max(np.abs(finite))) or 1.0
        vmin, vmax = (
            (-lim, lim) if spec.get("scale", "db") != "ratio" else (float(finite.min()), float(finite.max()))
        )
        center = 0.0 if spec.get("scale", "db") != "ratio" else 1.0
        norm = TwoSlopeNorm(vcenter=center, vmin=min(vmin, center - 1e-9), vmax=max(vmax, center + 1e-9))
        cmap = "RdBu_r"
    else:
        norm, cmap = None, "viridis"
    n = len(facets)
    ncol = int(spec.get("columns", min(n, 3)))
    nrow = math.ceil(n / ncol)
    cw = max(3.6, 0.42 * len(xs) + 1.4)
    ch = max(3.0, 0.36 * len(ys) + 1.2)
    fig, axes = plt.subplots(
        nrow, ncol, figsize=(cw * ncol + 1.2, ch * nrow + 0.8), squeeze=False, constrained_layout=True
    )
    annotate = spec.get("annotate", len(xs) <= 16 and len(ys) <= 16)
    im = None
    for i, (fv, z) in enumerate(zip(facets, grids)):
        ax = axes[i // ncol][i % ncol]
        im = ax.imshow(
            np.ma.masked_invalid(z),
            origin="lower",
            aspect="auto",
            cmap=cmap,
            norm=norm,
            interpolation="nearest",
        )
        ax.set_xticks(range(len(xs)), [_label(v) for v in xs], rotation=45, fontsize=8)
        ax.set_yticks(range(len(ys)), [_label(v) for v in ys], fontsize=8)
        ax.set_xlabel(f"{xn}{_unit(xn)}")
        ax.set_ylabel(f"{yn}{_unit(yn)}")
        if facet:
            ax.set_title(
                f"{facet} = {_label(fv)}{_unit(facet).replace('[', '').replace(']', '')}", fontsize=10
            )
        if annotate:
            for (yi, xi), v in np.ndenumerate(z):
                if np.isfinite(v):
                    ax.text(
                        xi,
                        yi,
                        f"{v:.3g}" if abs(v) < 1e3 else f"{v:.2e}",
                        ha="center",
                        va="center",
                        fontsize=6,
                    )
    for j in range(n, nrow * ncol):
        axes[j // ncol][j % ncol].set_visible(False)
    fig.colorbar(im, ax=axes.ravel().tolist(), label=clabel, shrink=0.9)
    title = spec.get("title") or f"{study.name}: {metric} over {xn} x {yn}" + (
        " (" + ", ".join(f"{k} = {v}" for k, v in spec["where"].items()) + ")" if spec.get("where") else ""
    )
    if most > 1:
        title += f" (mean of up to {most} cases per cell)"
    fig.suptitle(_wrap(title, int(11 * (cw * ncol + 1.2))), fontsize=10)
    return _save(fig, path, plt)


def _sort_key(v):
    return (0, v, "") if isinstance(v, (int, float)) and not isinstance(v, bool) else (1, 0, str(v))


def pareto_front(x, y) -> list[int]:
    """Indices of the non-dominated points (minimising both), by increasing x."""
    order = sorted(range(len(x)), key=lambda i: (x[i], y[i]))
    front, best = [], math.inf
    for i in order:
        if y[i] < best:
            front.append(i)
            best = y[i]
    return front


def _colors(rows, cname):
    """(values, colour spec, legend entries) for colouring by a column."""
    vals = [r.get(cname) for r in rows] if cname else [None] * len(rows)
    numeric = cname and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals if v is not None
    )
    return vals, bool(numeric)


def _scatter_points(ax, plt, rows, xs, ys, cname, cbar_label):
    vals, numeric = _colors(rows, cname)
    if cname and numeric and any(v is not None for v in vals):
        num = [v for v in vals if v is not None]
        idx_num = [i for i, v in enumerate(vals) if v is not None]
        sc = ax.scatter(
            [xs[i] for i in idx_num],
            [ys[i] for i in idx_num],
            c=[float(v) for v in num],
            cmap="viridis",
            s=22,
            alpha=0.85,
            edgecolors="none",
        )
        plt.colorbar(sc, ax=ax, label=cbar_label)
        other = [i for i, v in enumerate(vals) if v is None]
        if other:
            groups = sorted({_label(rows[i].get("variant")) for i in other})
            for g, m in zip(groups, "sXD^v<>"):
                ii = [i for i in other if _label(rows[i].get("variant")) == g]
                ax.scatter(
                    [xs[i] for i in ii],
                    [ys[i] for i in ii],
                    marker=m,
                    c="black",
                    s=26,
                    label=f"{g} ({cname} not set)",
                )
    elif cname:
        groups = sorted({_key(v) for v in vals}, key=_sort_key)
        for g in groups:
            ii = [i for i, v in enumerate(vals) if _key(v) == g]
            ax.scatter(
                [xs[i] for i in ii], [ys[i] for i in ii], s=22, alpha=0.85, label=f"{cname} = {_label(g)}"
            )
    else:
        ax.scatter(xs, ys, s=22, alpha=0.85)


def pareto(table, spec, path, study):
    plt = _plt()
    xn, yn = spec["x"], spec["y"]
    rows = [
        r
        for r in _rows(table)
        if r.get("status") == "ok"
        and r.get(xn) is not None
        and r.get(yn) is not None
        and _matches(r, spec.get("where"))
    ]
    if not rows:
        raise ValueError(f"pareto of {yn} vs {xn}: no successful rows to plot")
    agg_txt = ""
    if spec.get("group_by"):
        rows, agg_txt = _aggregate(rows, spec["group_by"], xn, yn, spec.get("aggregate", ["mean", "mean"]))
    xs = [float(r[xn]) for r in rows]
    ys = [float(r[yn]) for r in rows]
    fig, ax = plt.subplots(figsize=(7.5, 5.2), constrained_layout=True)
    _scatter_points(
        ax, plt, rows, xs, ys, spec.get("color"), f"{spec.get('color')}{_unit(spec.get('color'))}"
    )
    front = pareto_front(xs, ys)
    ax.plot([xs[i] for i in front], [ys[i] for i in front], "-", color="crimson", lw=1.2, zorder=3)
    ax.scatter(
        [xs[i] for i in front],
        [ys[i] for i in front],
        s=60,
        facecolors="none",
        edgecolors="crimson",
        linewidths=1.4,
        zorder=4,
        label=f"Pareto front ({len(front)} of {len(rows)} {'points' if spec.get('group_by') else 'cases'})",
    )
    if spec.get("log_x"):
        ax.set_xscale("log")
    if spec.get("log_y"):
        ax.set_yscale("log")
    agg = spec.get("aggregate", ["mean", "mean"]) if spec.get("group_by") else ["", ""]
    ax.set_xlabel(f"{agg[0]} {xn}{_unit(xn)}".strip())
    ax.set_ylabel(f"{agg[1]} {yn}{_unit(yn)}".strip())
    if spec.get("group_by"):
        for x, y, r in zip(xs, ys, rows):
            ax.annotate(r["_group"], (x, y), textcoords="offset points", xytext=(5, 4), fontsize=7)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    where = spec.get("where")
    ax.set_title(
        _wrap(
            spec.get("title")
            or f"{study.name}: {yn} vs {xn}, both minimised"
            + (f" ({', '.join(f'{k} = {v}' for k, v in where.items())})" if where else "")
            + agg_txt,
            80,
        ),
        fontsize=10,
    )
    return _save(fig, path, plt)


_AGG = {"mean": np.mean, "max": np.max, "min": np.min, "median": np.median}


def _aggregate(rows, group_by, xn, yn, how):
    """One point per group of rows with equal group_by values: x and y
    aggregated with how = [x function, y function] (mean, max, min, median)."""
    if isinstance(how, str):
        how = [how, how]
    for h in how:
        if h not in _AGG:
            raise ValueError(f"aggregate must be one of {', '.join(_AGG)}")
    groups = {}
    for r in rows:
        groups.setdefault(tuple(_key(r.get(k)) for k in group_by), []).append(r)
    out = []
    for key, rs in groups.items():
        first = dict(rs[0])
        first[xn] = float(_AGG[how[0]]([r[xn] for r in rs]))
        first[yn] = float(_AGG[how[1]]([r[yn] for r in rs]))
        first["_group"] = ", ".join(
            str(v) if k == "variant" else f"{k} = {_label(v)}" for k, v in zip(group_by, key) if v is not None
        )
        out.append(first)
    n = {len(rs) for rs in groups.values()}
    return out, (
        f"; one point per {', '.join(group_by)} ({how[0]} / {how[1]} over "
        f"{'/'.join(str(k) for k in sorted(n))} cases each)"
    )


def _wrap(text, width):
    import textwrap

    return "\n".join(textwrap.wrap(text, width)) or text


def scatter(table, spec, path, study):
    plt = _plt()
    xn, yn = spec["x"], spec["y"]
    rows, ylabel = _with_baseline(_rows(table), spec, study, yn)
    rows = [r for r in rows if r.get(xn) is not None and np.isfinite(r["_value"])]
    if not rows:
        raise ValueError(f"scatter of {yn} vs {xn}: no successful rows to plot")
    xs = [float(r[xn]) for r in rows]
    ys = [r["_value"] for r in rows]
    fig, ax = plt.subplots(figsize=(7.5, 5.0), constrained_layout=True)
    _scatter_points(
        ax, plt, rows, xs, ys, spec.get("color"), f"{spec.get('color')}{_unit(spec.get('color'))}"
    )
    if spec.get("baseline") and spec.get("scale", "db") in ("db", "percent"):
        ax.axhline(0.0, color="black", lw=0.8)
    elif spec.get("baseline"):
        ax.axhline(1.0, color="black", lw=0.8)
    if spec.get("log_x"):
        ax.set_xscale("log")
    if spec.get("log_y"):
        ax.set_yscale("log")
    ax.set_xlabel(f"{xn}{_unit(xn)}")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="best")
    ax.set_title(_wrap(spec.get("title") or f"{study.name}: {yn} vs {xn}", 80), fontsize=10)
    return _save(fig, path, plt)


def _sci_ticks(ax):
    """Scientific tick labels on linear axes with small numbers (e.g. metres)."""
    for axis, scale in (("x", ax.get_xscale()), ("y", ax.get_yscale())):
        if scale == "linear":
            ax.ticklabel_format(axis=axis, style="sci", scilimits=(-2, 4), useOffset=False)


def _save(fig, path, plt):
    for ax in fig.axes:
        if ax.get_label() != "<colorbar>" and not ax.images:
            try:
                _sci_ticks(ax)
            except AttributeError:  # categorical or non-scalar axes
                pass
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


KINDS = {"heatmap": heatmap, "pareto": pareto, "scatter": scatter}


def make_plots(study, table, plot_dir, prefix="", warn=None) -> list[tuple[Path, dict]]:
    """Draw every [[plot]] of the study; returns (path, spec) per figure drawn.

    A figure that cannot be drawn (e.g. no successful rows yet) is skipped
    with a warning, so a partial sweep still gets the others."""
    warn = warn or (lambda m: print(f"warning: {m}"))
    out = []
    for i, spec in enumerate(study.plots, 1):
        name = spec.get("file") or f"{spec['kind']}_{i}.png"
        path = Path(plot_dir) / f"{prefix}{name}"
        try:
            out.append((KINDS[spec["kind"]](table, spec, path, study), spec))
        except (KeyError, ValueError) as e:
            warn(f"plot {i} ({spec['kind']}) not drawn: {e}")
    return out
