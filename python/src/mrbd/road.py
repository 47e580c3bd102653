"""The internal road profiles of docs/road.md, written from the documentation
(not from the FMU's sources) for the independent reference (mrbd.reference)
and for anyone who wants the road an FMU run drove over.

A profile is a function of the distance x [m] along the road, flat before its
start. Its kinks (where the slope or the curvature jumps) are `breakpoints`
[m]; `height(x, piece)` evaluates the piece a tyre is on (the number of
breakpoints it has passed), so a caller that stops at every arrival at a
breakpoint never smears a kink:

    road = Iso8608(gd0=iso_class_gd0("C"), seed=7)
    z, slope = road.height(np.array([1.0, 2.0]), piece=1)

Everything is SI: m, m^3 (G_d), cycles/m (n).
"""

import math

import numpy as np

#: Reference spatial frequency of ISO 8608 [cycles/m].
N0 = 0.1
#: Intervals of the band per octave, one cosine each.
LINES_PER_OCTAVE = 24
CLASSES = "ABCDEFGH"


def iso_class_gd0(name):
    """G_d(n0) [m^3] of ISO 8608 class `name` (A..H, or 1..8): the class's geometric mean."""
    index = CLASSES.index(name.upper()) if isinstance(name, str) else int(name) - 1
    if not 0 <= index < len(CLASSES):
        raise ValueError(f"ISO 8608 class {name!r} is not A..H (1..8)")
    return 16e-6 * 4.0**index


def class_line(n, gd0, waviness=2.0):
    """The class's displacement PSD G_d(n) [m^3] at n [cycles/m]."""
    return gd0 * (np.asarray(n, dtype=float) / N0) ** (-waviness)


def splitmix64(seed):
    """SplitMix64 (Steele, Lea and Flood 2014): an endless stream of 64-bit integers."""
    mask = (1 << 64) - 1
    state = seed & mask
    while True:
        state = (state + 0x9E3779B97F4A7C15) & mask
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
        yield z ^ (z >> 31)


class Sine:
    """z = A sin(2 pi x / wavelength) for x >= 0."""

    breakpoints = (0.0,)

    def __init__(self, amplitude=0.035, wavelength=2.0):
        self.amplitude, self.k = float(amplitude), 2.0 * math.pi / wavelength

    def height(self, x, piece):
        if piece == 0:
            return 0.0 * x, 0.0 * x
        return self.amplitude * np.sin(self.k * x), self.amplitude * self.k * np.cos(self.k * x)


class Iso8608:
    """One realisation of an ISO 8608 road: a sum of cosines, one per 1/24
    octave of the band, each with the class's variance of its interval and a
    phase from SplitMix64 (docs/road.md#iso-8608-random-road)."""

    breakpoints = (0.0,)

    def __init__(self, gd0, waviness=2.0, n_min=0.011, n_max=2.83, seed=1):
        if not (0.0 < n_min < n_max and math.isfinite(n_max)):
            raise ValueError(f"the band needs 0 < n_min < n_max cycles/m (got {n_min}, {n_max})")
        count = max(1, math.ceil(LINES_PER_OCTAVE * math.log2(n_max / n_min) - 1e-9))
        edges = n_min * (n_max / n_min) ** (np.arange(count + 1) / count)
        # The class's variance in each interval, integrated in closed form.
        if waviness == 1.0:
            power = gd0 * N0 * np.log(edges[1:] / edges[:-1])
        else:
            e = 1.0 - waviness
            power = gd0 * N0 / e * ((edges[1:] / N0) ** e - (edges[:-1] / N0) ** e)
        self.n = np.sqrt(edges[1:] * edges[:-1])
        self.amplitude = np.sqrt(2.0 * power)
        stream = splitmix64(int(seed))
        self.phase = np.array([2.0 * math.pi * ((next(stream) >> 11) * 2.0**-53) for _ in range(count)])
        self.k = 2.0 * math.pi * self.n
        self.offset = float(np.sum(self.amplitude * np.cos(self.phase)))

    def height(self, x, piece):
        x = np.asarray(x, dtype=float)
        if piece == 0:
            return 0.0 * x, 0.0 * x
        arg = np.multiply.outer(x, self.k) + self.phase
        z = np.cos(arg) @ self.amplitude - self.offset
        slope = -np.sin(arg) @ (self.amplitude * self.k)
        if z.ndim == 0:
            return float(z), float(slope)
        return z, slope


class Bump:
    """A half-sine or cosine bump (a pothole when height < 0) of `length`
    starting `position` metres after the front tyre's start."""

    def __init__(self, height=0.1, length=0.5, position=5.0, shape="halfSine"):
        if not (length > 0.0 and position >= 0.0):
            raise ValueError(f"the bump needs length > 0 m and position >= 0 m (got {length}, {position})")
        if shape not in ("halfSine", "cosine"):
            raise ValueError(f"bump shape {shape!r} is not 'halfSine' or 'cosine'")
        self.h, self.length, self.position, self.shape = float(height), float(length), float(position), shape
        self.breakpoints = (self.position, self.position + self.length)

    def height(self, x, piece):
        if piece != 1:
            return 0.0 * x, 0.0 * x
        s = x - self.position
        if self.shape == "halfSine":
            q = math.pi / self.length
            return self.h * np.sin(q * s), self.h * q * np.cos(q * s)
        q = 2.0 * math.pi / self.length
        return 0.5 * self.h * (1.0 - np.cos(q * s)), 0.5 * self.h * q * np.sin(q * s)


def third_octave_psd(z, dx, segment, gd0, n_min=0.011, n_max=2.83, lines=193):
    """Welch's PSD of heights z (one every dx m, Hann segments of `segment` m,
    half overlap) averaged over the band's third octaves (8 lines of the
    construction each, ISO 8608's way of presenting a road spectrum):
    (centres [cycles/m], measured [m^3], the band average [m^3] of the class
    line G_d(n0) (n/n0)^-2).
    Welch's bins hold a line or none at the band's top; a third octave holds
    eight, so its average is the class line's within leakage."""
    from scipy.signal import welch

    nper = int(round(segment / dx))
    n, psd = welch(z, fs=1.0 / dx, window="hann", nperseg=nper, noverlap=nper // 2, detrend=False)
    edges = n_min * (n_max / n_min) ** (np.arange(0, lines + 1, 8) / lines)
    centres, measured, expected = [], [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        inside = (n >= lo) & (n < hi)
        measured.append(psd[inside].sum() * (n[1] - n[0]) / (hi - lo))
        expected.append(gd0 * N0**2 * (1.0 / lo - 1.0 / hi) / (hi - lo))
        centres.append(math.sqrt(lo * hi))
    return np.array(centres), np.array(measured), np.array(expected)
