"""Signal analysis used to compare the FMU with the paper's Sections 3.3-3.6.

Everything here is a plain function of numpy arrays (SI units in, SI units out);
nothing runs the FMU. mrbd_validation.paper.runs feeds it the FMU's outputs.

Power spectral density (the paper's Fig. 11, Eq. 56)
    psd() is scipy.signal.welch with these fixed choices, stated once here and in
    the report:
      * one-sided density, unit^2/Hz (battery.a -> (m/s^2)^2/Hz, battery.z -> m^2/Hz);
      * Hann window, nperseg = 4096 samples (4.096 s at the FMU output interval of
        1 ms, so a frequency resolution of 0.244 Hz), 50 % overlap, mean removed
        from each segment (detrend="constant");
      * if the record is shorter than nperseg, one segment of the whole record;
      * the WHOLE record is used, start-up transient included (every state starts
        at zero at t = 0, and the front tyre meets the sine at t = 0). The paper's
        Fig. 8/9 show the transient and its PSD peaks lie at the system's natural
        frequencies rather than at the excitation frequency, which only the free
        transient can produce; so the transient is kept, as the paper appears to do.
    With this scaling, the integral of the PSD over all frequencies equals the
    variance (mean square after removing the mean) of the signal, up to the
    window's leakage: band_integral(psd(x)) ~= var(x). That is the paper's E_total
    (Eq. 56): a mean square, in unit^2, NOT an energy in joules.

Energy balance (the paper's Eq. 55-57, made consistent as in docs/model.md)
    E_dis   = integral of P dt, P = n_pad * sum_i c0(I_i) * (mount deflection rate_i)^2,
              in J; the FMU reports it as mount.energy and P as mount.power.
    E_total = integral of S_x(f) df of the battery signal (as the paper does), in
              (m/s^2)^2 for the acceleration or m^2 for the displacement.
    E_trans = E_total - E_dis (Eq. 57 as printed). The two terms have different
              units, so E_trans is computed only to show that it is not a physical
              quantity; energy_balance() returns it with that label.

Peak tables
    force_velocity_peaks():   Table 4 form, (velocity at max force, max force) and
                              (velocity at min force, min force).
    psd_peak():               Table 5 form, peak PSD in dB/Hz and its frequency.
    transmissibility_peaks(): Table 6 form, local maxima of T(f) in the bands
                              0.1-10 Hz and 10-50 Hz, plus the band maximum.
"""

import math

import numpy as np
from scipy.signal import find_peaks, welch

#: Welch settings (see the module docstring).
WELCH_NPERSEG = 4096
WELCH_WINDOW = "hann"
WELCH_OVERLAP = 0.5
WELCH_DETREND = "constant"

#: Table 6 bands (SAE J2380 grouping used by the paper), Hz.
LOW_BAND = (0.1, 10.0)
MEDIUM_BAND = (10.0, 50.0)
BANDS = {"0.1-10 Hz": LOW_BAND, "10-50 Hz": MEDIUM_BAND}

#: Upper frequency of the paper's Fig. 11 and of E_total, Hz.
PSD_FMAX = 50.0


def welch_settings_text(fs=1000.0, nperseg=WELCH_NPERSEG) -> str:
    """One sentence describing the Welch settings, for the report."""
    return (
        f"scipy.signal.welch, one-sided density, {WELCH_WINDOW} window, "
        f"nperseg = {nperseg} samples ({nperseg / fs:g} s at {fs:g} Hz, resolution "
        f"{fs / nperseg:.3f} Hz), {WELCH_OVERLAP:.0%} overlap, mean removed per segment; "
        "the whole record is used, start-up transient included"
    )


def sample_rate(time) -> float:
    """Sampling rate [Hz] of a uniformly sampled time vector [s].

    Raises ValueError if the spacing is not uniform to 1e-6 relative."""
    t = np.asarray(time, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError("time must be a 1-D array of at least 2 samples")
    dt = np.diff(t)
    h = (t[-1] - t[0]) / (t.size - 1)
    if not h > 0 or np.max(np.abs(dt - h)) > 1e-6 * h:
        raise ValueError("time must be uniformly spaced and increasing")
    return 1.0 / h


def psd(signal, fs, nperseg=WELCH_NPERSEG):
    """Welch PSD of `signal` sampled at `fs` [Hz].

    Returns (f [Hz], S [unit^2/Hz]), one-sided. See the module docstring for
    the window, overlap and detrending; nperseg is clipped to the record length.
    """
    x = np.asarray(signal, dtype=float)
    if x.ndim != 1 or x.size < 8:
        raise ValueError("signal must be a 1-D array of at least 8 samples")
    n = min(int(nperseg), x.size)
    return welch(
        x,
        fs=fs,
        window=WELCH_WINDOW,
        nperseg=n,
        noverlap=int(n * WELCH_OVERLAP),
        detrend=WELCH_DETREND,
        scaling="density",
        return_onesided=True,
    )


def to_db(S, ref=1.0):
    """10*log10(S/ref): dB re ref unit^2/Hz (the paper's dB/Hz). -inf for 0."""
    S = np.asarray(S, dtype=float)
    with np.errstate(divide="ignore"):
        return 10.0 * np.log10(S / ref)


def band_integral(f, S, fmin=None, fmax=None) -> float:
    """Trapezoidal integral of S over fmin <= f <= fmax (the paper's Eq. 56).

    With S from psd() this is the mean square of the signal in the band
    (unit^2); over all frequencies it equals the variance."""
    f = np.asarray(f, dtype=float)
    S = np.asarray(S, dtype=float)
    keep = np.ones(f.size, dtype=bool)
    if fmin is not None:
        keep &= f >= fmin
    if fmax is not None:
        keep &= f <= fmax
    if keep.sum() < 2:
        return 0.0
    return float(np.trapezoid(S[keep], f[keep]))


def psd_peak(f, S, fmin=0.0, fmax=PSD_FMAX):
    """Largest PSD value in fmin <= f <= fmax, excluding f = 0.

    Returns dict f_hz, value (unit^2/Hz), db (dB re 1 unit^2/Hz)."""
    f = np.asarray(f, dtype=float)
    S = np.asarray(S, dtype=float)
    keep = (f > 0) & (f >= fmin) & (f <= fmax)
    if not keep.any():
        raise ValueError("no PSD bins in the requested band")
    idx = np.nonzero(keep)[0]
    i = idx[np.argmax(S[idx])]
    return {"f_hz": float(f[i]), "value": float(S[i]), "db": float(to_db(S[i]))}


def cumulative_energy(time, power):
    """E(t) = integral_0^t P dt [J] by the trapezoidal rule, E(time[0]) = 0."""
    t = np.asarray(time, dtype=float)
    p = np.asarray(power, dtype=float)
    out = np.zeros(t.size)
    if t.size > 1:
        out[1:] = np.cumsum(0.5 * (p[1:] + p[:-1]) * np.diff(t))
    return out


def dissipated_energy(time, power=None, energy=None) -> dict:
    """E_dis [J] of the paper's Eq. 55 made consistent (docs/model.md).

    energy: the FMU's mount.energy (integrated inside the FMU with the
    model's own error control); power: the FMU's mount.power [W]. Returns
    dict with "fmu" (mount.energy at the end, minus at the start), "trapezoid"
    (the trapezoidal integral of power, a check of the first) and "value"
    (the FMU's number if given, else the trapezoid)."""
    out = {"fmu": math.nan, "trapezoid": math.nan}
    if energy is not None:
        e = np.asarray(energy, dtype=float)
        out["fmu"] = float(e[-1] - e[0])
    if power is not None:
        out["trapezoid"] = float(cumulative_energy(time, power)[-1])
    out["value"] = out["fmu"] if energy is not None else out["trapezoid"]
    return out


def energy_balance(
    time, signal, power=None, energy=None, signal_unit="m/s^2", fmax=PSD_FMAX, nperseg=WELCH_NPERSEG
) -> dict:
    """The paper's Eq. 55-57 evaluated on one run.

    time [s], signal: battery acceleration [m/s^2] or displacement [m];
    power [W] / energy [J]: the FMU's mount.power / mount.energy.
    Returns dict:
      E_dis [J], E_dis_trapezoid [J]   (Eq. 55 made consistent)
      E_total [signal_unit^2]          (Eq. 56: integral of the PSD, 0..fmax Hz)
      E_trans = E_total - E_dis        (Eq. 57 as printed; mixed units, not physical)
      psd_peak: dict of psd_peak()     (Table 5 "S_x max" in dB/Hz and its frequency)
      variance [signal_unit^2]         (for comparison with E_total)
      units: dict of the unit of each entry
    """
    fs = sample_rate(time)
    f, S = psd(signal, fs, nperseg)
    e_total = band_integral(f, S, 0.0, fmax)
    dis = dissipated_energy(time, power, energy)
    u2 = f"({signal_unit})^2"
    return {
        "E_dis": dis["value"],
        "E_dis_trapezoid": dis["trapezoid"],
        "E_total": e_total,
        "E_trans": e_total - dis["value"],
        "psd_peak": psd_peak(f, S, 0.0, fmax),
        "variance": float(np.var(np.asarray(signal, dtype=float))),
        "units": {
            "E_dis": "J",
            "E_total": u2,
            "E_trans": f"{u2} - J (mixed units: not a physical quantity)",
            "psd_peak": f"dB re 1 {u2}/Hz",
        },
    }


def force_velocity_peaks(velocity, force) -> dict:
    """Table 4 form: the maximum restoring and compressing forces.

    restore = (velocity at the largest force, largest force),
    compress = (velocity at the smallest force, smallest force), in the
    units of the inputs (m/s, N)."""
    v = np.asarray(velocity, dtype=float)
    F = np.asarray(force, dtype=float)
    i_max, i_min = int(np.argmax(F)), int(np.argmin(F))
    return {"restore": (float(v[i_max]), float(F[i_max])), "compress": (float(v[i_min]), float(F[i_min]))}


def local_maxima(f, T, fmin, fmax, rel_prominence=0.01):
    """Interior local maxima of T(f) with fmin <= f <= fmax.

    A peak must stand out by at least rel_prominence * (its own height)
    (scipy.signal.find_peaks prominence), so ripples from round-off are not
    counted. Returns a list of (f_hz, T) sorted by frequency."""
    f = np.asarray(f, dtype=float)
    T = np.asarray(T, dtype=float)
    idx, props = find_peaks(T, prominence=0.0)
    out = []
    for i, prom in zip(idx, props["prominences"]):
        if fmin <= f[i] <= fmax and prom >= rel_prominence * T[i]:
            out.append((float(f[i]), float(T[i])))
    return out


def transmissibility_peaks(f, T, bands=None) -> dict:
    """Table 6 form: per band, the local maxima and the band maximum.

    Returns {band name: {"peaks": [(f, T), ...], "max": (f, T),
    "max_at_edge": bool}}; max_at_edge is True when the band's largest value
    sits on a band edge (the curve is monotonic there: no resonance peak)."""
    bands = bands or BANDS
    f = np.asarray(f, dtype=float)
    T = np.asarray(T, dtype=float)
    out = {}
    for name, (lo, hi) in bands.items():
        keep = np.nonzero((f >= lo) & (f <= hi))[0]
        i = keep[np.argmax(T[keep])]
        out[name] = {
            "peaks": local_maxima(f, T, lo, hi),
            "max": (float(f[i]), float(T[i])),
            "max_at_edge": bool(i in (keep[0], keep[-1])),
        }
    return out


def steady_window(time, fraction=0.6):
    """Mask of the samples with t >= fraction * t_end (default: t >= 12 s of a
    20 s run, the time at which the paper's Sec. 3.3 calls the response stable)."""
    t = np.asarray(time, dtype=float)
    return t >= t[0] + fraction * (t[-1] - t[0])


def steady_amplitude(time, x, fraction=0.6) -> float:
    """max |x| over the steady window of steady_window()."""
    x = np.asarray(x, dtype=float)
    return float(np.max(np.abs(x[steady_window(time, fraction)])))


def peak_to_peak_reduction(ptp_reference, ptp) -> float:
    """100 * (1 - ptp / ptp_reference) [%]: positive = reduction."""
    return 100.0 * (1.0 - ptp / ptp_reference) if ptp_reference > 0 else math.nan
