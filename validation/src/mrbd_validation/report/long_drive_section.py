"""The validation report's section "Long drives": 1 200 s on the sine road and on an ISO 8608
class C road, bolted, MRE at 0/1/2 A and semi-active with either adaptation law, per 100 s window
(mrbd_validation.long_drive runs them through the packaged FMU).

    runs = long_drive_section.run(fmu_path, log=print)
    long_drive_section.add(doc, runs)
"""

from mrbd_validation import long_drive as ld

PASSIVE = ("MRE 0 A", "MRE 1 A", "MRE 2 A")
SEMI_ACTIVE = ("semi-active, paper's law", "semi-active, leakage")


def run(fmu_path, stop_time=ld.STOP_TIME, log=print):
    """All the long drives: {"stop_time": s, "drives": {(road, config): long_drive.Drive}}."""
    return {"stop_time": stop_time, "drives": ld.run_all(fmu_path, stop_time=stop_time, log=log)}


def summary(runs):
    """Per road: the worst window of each semi-active law relative to its first window, and the
    best passive current (lowest RMS over the whole drive) with its RMS."""
    out = {}
    for road in ld.ROADS:
        drives = {name: runs["drives"][(road, name)] for name in ld.CONFIGS}
        whole = {name: _rms(d) for name, d in drives.items()}
        best = min(PASSIVE, key=whole.get)
        out[road] = {
            "best_passive": best,
            "whole_rms": whole,
            "worst_over_first": {
                name: max(w["rms_a"] for w in drives[name].windows) / drives[name].windows[0]["rms_a"] - 1.0
                for name in SEMI_ACTIVE
            },
            "cpu_spread": {
                name: max(w["cpu_s"] for w in drives[name].windows)
                / min(w["cpu_s"] for w in drives[name].windows)
                for name in SEMI_ACTIVE
            },
        }
    return out


def _rms(d):
    a = d.acceleration[1:]
    return float((a**2).mean() ** 0.5)


def add(d, runs):
    """The section in the report's document model."""
    stop = runs["stop_time"]
    n_win = int(round(stop / ld.WINDOW))
    s = summary(runs)
    d.h(2, f"Long drives: the adaptation laws over {stop:g} s")
    d.p(
        f"{stop:g} s on each road, outputs every {1e3 * ld.STEP:g} ms, the FMU stepped through fmpy; RMS and "
        f"peak battery.a per {ld.WINDOW:g} s window. The semi-active controller runs with the paper's "
        "adaptation law (control.adaptation = paper, the default) and with the leakage "
        '(control.adaptation = leakage, control.leakage = 0.1 /s); docs/controller.md, "Long drives", '
        "explains the drift of the first and the choice of the second."
    )
    windows = [f"{w * ld.WINDOW:g}-{(w + 1) * ld.WINDOW:g} s" for w in range(n_win)]
    for road in ld.ROADS:
        d.h(3, road)
        for what, key in (("RMS", "rms_a"), ("peak", "peak_a")):
            d.p(f"{what} battery.a per window [m/s²]:")
            d.table(
                ["configuration", *windows],
                [
                    [name, *(f"{w[key]:.3f}" for w in runs["drives"][(road, name)].windows)]
                    for name in ld.CONFIGS
                ],
            )
        d.p("The semi-active estimates at the end of each window, and the CPU time of each window [s]:")
        rows = []
        for name in SEMI_ACTIVE:
            ws = runs["drives"][(road, name)].windows
            for est in ld.ESTIMATES:
                rows.append([f"{name}: {est}", *(f"{w[est]:.4g}" for w in ws)])
            rows.append([f"{name}: CPU [s]", *(f"{w['cpu_s']:.2f}" for w in ws)])
        best = s[road]["best_passive"]
        rows.append(
            [
                f"{best} (best passive): CPU [s]",
                *(f"{w['cpu_s']:.2f}" for w in runs["drives"][(road, best)].windows),
            ]
        )
        d.table(["", *windows], rows)
        r = s[road]
        paper, leaky = SEMI_ACTIVE
        rms, worst, spread = r["whole_rms"], r["worst_over_first"], r["cpu_spread"]
        d.p(
            f"Over the whole drive: the best passive current is {best} (RMS {rms[best]:.3f} m/s²), "
            f"bolted {rms['bolted']:.3f} m/s², the paper's law {rms[paper]:.3f} m/s² (its worst window "
            f"{100 * worst[paper]:+.1f} % against its first), the leakage {rms[leaky]:.3f} m/s² (worst "
            f"window {100 * worst[leaky]:+.1f} % against its first; "
            f"{100 * (rms[leaky] / rms[best] - 1):+.1f} % against {best}). The CPU of the windows: within a "
            f"factor {spread[leaky]:.2f} of each other with the leakage, {spread[paper]:.2f} with the "
            "paper's law."
        )
