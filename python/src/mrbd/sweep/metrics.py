"""The metrics a study can ask for, each a plain function of one run's outputs.

Every metric is computed over the metric window [metrics_from, stop_time] of
the study (default: the whole run, start-up transient included, as the rest of
the project does), except `energy`, which is mount.energy at the end of the
run (the energy dissipated since t = 0). SI units throughout.

Band RMS values use the project's Welch PSD (signal_analysis.psd: Hann window,
4096-sample segments, 50 % overlap, mean removed per segment) and integrate it
over the band: rms = sqrt(integral of S over fmin <= f <= fmax). The paper's
bands are 0.1-10 Hz ("low") and 10-50 Hz ("medium"); the frequency
resolution is 1 / (segment length), 0.244 Hz at a 1 ms output interval, or
1 / window if the window is shorter than one segment.
"""

from dataclasses import dataclass

import numpy as np

from mrbd import signal_analysis as sa


@dataclass(frozen=True)
class Metric:
    name: str
    unit: str
    description: str
    outputs: tuple  # FMU output variables it needs
    windowed: bool  # computed over the metric window (else: value at the end)


def _band_rms(fmin, fmax):
    def fn(t, s, memo):
        fs = sa.sample_rate(t)
        if fs < 2 * fmax:
            raise ValueError(
                f"output interval too coarse for the {fmin:g}-{fmax:g} Hz band "
                f"(sampling {fs:g} Hz, Nyquist {fs / 2:g} Hz)"
            )
        # One PSD of battery.a serves every band of the case.
        if "psd battery.a" not in memo:
            memo["psd battery.a"] = sa.psd(s["battery.a"], fs)
        f, S = memo["psd battery.a"]
        return float(np.sqrt(sa.band_integral(f, S, fmin, fmax)))

    return fn


def _peak_pair(a, b):
    def fn(_t, s, _memo):
        return float(max(np.max(np.abs(s[a])), np.max(np.abs(s[b]))))

    return fn


METRICS = {
    m.name: m
    for m in (
        Metric("rms_a", "m/s2", "RMS of the battery acceleration battery.a", ("battery.a",), True),
        Metric("peak_a", "m/s2", "peak |battery.a|", ("battery.a",), True),
        Metric("ptp_z", "m", "peak-to-peak battery displacement battery.z", ("battery.z",), True),
        Metric(
            "rms_a_low",
            "m/s2",
            "RMS of battery.a in the paper's low band 0.1-10 Hz (Welch PSD)",
            ("battery.a",),
            True,
        ),
        Metric(
            "rms_a_mid",
            "m/s2",
            "RMS of battery.a in the paper's medium band 10-50 Hz (Welch PSD)",
            ("battery.a",),
            True,
        ),
        Metric(
            "peak_force",
            "N",
            "peak |mount force| over the front and rear mounts (the bolt reactions when bolted)",
            ("mount.front.force", "mount.rear.force"),
            True,
        ),
        Metric(
            "peak_deflection",
            "m",
            "peak |mount deflection| over the front and rear mounts (0 when bolted)",
            ("mount.front.deflection", "mount.rear.deflection"),
            True,
        ),
        Metric(
            "energy",
            "J",
            "energy dissipated by the mounts since t = 0: mount.energy at the end",
            ("mount.energy",),
            False,
        ),
    )
}

_FUNCTIONS = {
    "rms_a": lambda _t, s, _m: float(np.sqrt(np.mean(s["battery.a"] ** 2))),
    "peak_a": lambda _t, s, _m: float(np.max(np.abs(s["battery.a"]))),
    "ptp_z": lambda _t, s, _m: float(np.ptp(s["battery.z"])),
    "rms_a_low": _band_rms(*sa.LOW_BAND),
    "rms_a_mid": _band_rms(*sa.MEDIUM_BAND),
    "peak_force": _peak_pair("mount.front.force", "mount.rear.force"),
    "peak_deflection": _peak_pair("mount.front.deflection", "mount.rear.deflection"),
    "energy": lambda _t, s, _m: float(s["mount.energy"][-1]),
}

#: Default metric list of a study (all of them, in this order).
DEFAULT_METRICS = tuple(METRICS)


def needed_outputs(names) -> list[str]:
    """FMU outputs the metrics `names` need, in a stable order."""
    out = []
    for n in names:
        for o in METRICS[n].outputs:
            if o not in out:
                out.append(o)
    return out


def window_mask(time, metrics_from: float) -> np.ndarray:
    """Samples with t >= metrics_from (to a billionth of a sample spacing)."""
    t = np.asarray(time, dtype=float)
    eps = 1e-9 * (t[1] - t[0]) if t.size > 1 else 0.0
    return t >= metrics_from - eps


def compute(result, names, metrics_from: float = 0.0) -> dict:
    """{metric: value} for one run.

    result: fmpy's structured array, or a dict of arrays (mrbd.stepper.Run), with
    'time' and the outputs of needed_outputs(names); metrics_from: start of the
    metric window, s."""
    t_all = np.asarray(result["time"], dtype=float)
    keep = window_mask(t_all, metrics_from)
    if keep.sum() < 8:
        raise ValueError(f"the metric window [{metrics_from:g} s, end] holds fewer than 8 samples")
    whole = {n: np.asarray(result[n], dtype=float) for n in needed_outputs(names)}
    win = {n: v[keep] for n, v in whole.items()}
    t_win = t_all[keep]
    out, memo = {}, {}
    for n in names:
        m = METRICS[n]
        out[n] = _FUNCTIONS[n](t_win, win, memo) if m.windowed else _FUNCTIONS[n](t_all, whole, {})
    return out


#: The FMU's validity monitors (docs/model.md, "Where the model stops being valid"): episodes
#: since the start, carried in every row so that a sweep can tell valid cases from the rest.
VALIDITY = ("validity.tyreLiftOff", "validity.suspensionTravel", "validity.mreDeflection", "validity.mreRate")


def validity_counts(result) -> dict:
    """{count name: episodes} of one run: the stepper's counts (Run.validity), or the last
    sample of recorded Integer outputs (fmpy); None for a count the FMU does not have."""
    counts = getattr(result, "validity", None)
    out = {}
    for name in VALIDITY:
        if counts is not None:
            value = counts.get(name)
        else:
            try:
                value = int(result[name][-1])
            except (KeyError, ValueError, IndexError, TypeError):
                value = None
        out[name] = value
    return out


def left_valid_range(row) -> bool:
    """Whether a case's row counts any validity episode."""
    return any((row.get(name) or 0) > 0 for name in VALIDITY)
