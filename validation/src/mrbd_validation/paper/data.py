"""The paper's numbers, exactly as printed, once: every module of the study that quotes, plots or
compares with one of them imports it from here.

The paper: "Design and Dynamic Modeling of Magnetorheological Elastomer Battery Pack Dampers for
Electric Vehicles" (seed/000_23e3a303d9fa210f.txt). Also here: the cases its vehicle results cover
(configurations, with its labels) and the two readings of its Table 1 that the study runs.
"""

UNIT_READINGS = ("optimized", "paper_units")
CONFIGS = ("bolted", "mre_1A", "mre_2A")
CONFIG_LABEL = {"bolted": "WOMRBD (bolted)", "mre_1A": "MRBD 1A", "mre_2A": "MRBD 2A"}
READING_TEXT = {
    "optimized": "optimized (Table 1 in test-rig units, converted to SI: physical)",
    "paper_units": "paper_units (Table 1 printed numbers taken as SI: not physical)",
}

# ---------------------------------------------------------------------------
# The paper's numbers (seed/000_23e3a303d9fa210f.txt), exactly as printed
# ---------------------------------------------------------------------------

#: Table 3: (F_min N, F_max N, "hysteresis loop area [mm^2]").
TABLE3_PAPER = {
    "yu2016_1A": (-63.25, 64.43, 2045.28),
    "optimized_1A": (-74.5, 75.97, 2249.90),
    "yu2016_2A": (-109.1, 110.16, 3356.38),
    "optimized_2A": (-114.5, 115.92, 3357.77),
}
TABLE3_LABEL = {
    "yu2016_1A": "Yu et al. 1A",
    "optimized_1A": "Optimized 1A",
    "yu2016_2A": "Yu et al. 2A",
    "optimized_2A": "Optimized 2A",
}
TABLE3_AMPLITUDE_MM = 2.0
TABLE3_FREQUENCY_HZ = 4.0

#: Table 4: {(speed km/h, config): ((v, F) restore, (v, F) compress)}; v in m/s
#: (unit not printed), F in N.
TABLE4_PAPER = {
    (10, "bolted"): ((0.91, 2.36), (-1.14, -1.63)),
    (10, "mre_1A"): ((0.04, 8.89), (-0.05, -4.54)),
    (10, "mre_2A"): ((0.08, 21.59), (-0.08, -20.14)),
    (20, "bolted"): ((0.93, 1.79), (-1.07, -1.19)),
    (20, "mre_1A"): ((0.07, 22.08), (-0.08, -21.29)),
    (20, "mre_2A"): ((0.15, 38.48), (-0.14, -35.57)),
    (30, "bolted"): ((1.08, 1.01), (-1.19, -0.34)),
    (30, "mre_1A"): ((0.10, 36.16), (-0.10, -31.19)),
    (30, "mre_2A"): ((0.18, 54.40), (-0.18, -52.13)),
}

#: Table 5: {(speed, config): (S_x,max dB/Hz, at f Hz, E_tot "kW/Hz")}.
TABLE5_PAPER = {
    (10, "bolted"): (-47.45, 5.85, 0.0109),
    (10, "mre_1A"): (-57.75, 17.19, 0.00102),
    (10, "mre_2A"): (-55.65, 14.45, 0.00186),
    (20, "bolted"): (-51.55, 8.98, 0.00532),
    (20, "mre_1A"): (-57.75, 17.19, 0.00102),
    (20, "mre_2A"): (-55.65, 14.45, 0.00186),
    (30, "bolted"): (-53.17, 12.89, 0.00285),
    (30, "mre_1A"): (-61.54, 21.09, 0.000426),
    (30, "mre_2A"): (-58.85, 18.36, 0.000784),
}

#: Table 6: {(speed, config): [(T, f Hz), ...]} in the printed row order. The
#: row "0.117 @ 24.6, 0.126 @ 22.4" at 30 km/h has no WOMRBD entry; it is read
#: as MRBD 1A and MRBD 2A by column position.
TABLE6_PAPER = {
    (10, "bolted"): [(0.229, 3.9), (0.196, 6.4), (0.682, 12.7), (0.677, 13.3), (0.540, 15.6), (0.446, 34.8)],
    (10, "mre_1A"): [(0.224, 8.1), (0.398, 12.7), (0.199, 17.6), (0.127, 39.3)],
    (10, "mre_2A"): [(0.116, 16.3)],
    (20, "bolted"): [(0.139, 3.9), (0.199, 6.4), (0.412, 12.7), (0.409, 13.3), (0.326, 15.6), (0.269, 34.8)],
    (20, "mre_1A"): [(0.109, 8.1), (0.134, 12.9), (0.135, 13.9), (0.189, 18.9), (0.065, 39.2)],
    (20, "mre_2A"): [(0.079, 13.6), (0.116, 19.9)],
    (30, "bolted"): [(0.122, 3.9), (0.104, 6.4), (0.361, 12.7), (0.359, 13.3), (0.286, 15.6), (0.236, 34.8)],
    (30, "mre_1A"): [(0.069, 8.1), (0.083, 12.9), (0.082, 13.9), (0.069, 17.7), (0.117, 24.6), (0.043, 39.1)],
    (30, "mre_2A"): [(0.086, 13.4), (0.126, 22.4)],
}

#: The other numbers of Sec. 3.2-3.6 and the abstract.
PAPER = {
    "excitation_hz": {10: 1.39, 20: 2.78, 30: 4.17},
    "road_amplitude_m": 0.035,
    "ptp_reduction_pct": 94.88,
    # Sec. 3.3 "stable" accelerations, m/s^2. The sentence on 1A ("0.002 m/s^2 and
    # 0.01 m/s^2 lower than MRBD 2A") is ambiguous; read as the 1A values.
    "steady_acc": {
        (10, "mre_2A"): 0.014,
        (20, "mre_2A"): 0.014,
        (10, "mre_1A"): 0.002,
        (20, "mre_1A"): 0.01,
        (30, "mre_1A"): 0.001,
        (30, "mre_2A"): 0.003,
    },
    # Sec. 3.4 text: 54.4 N and -52.43 N (Table 4 prints -52.13 N), 36.16 / -31.19 N.
    "sec34_text": {(30, "mre_2A"): (54.4, -52.43), (30, "mre_1A"): (36.16, -31.19)},
    # Abstract: MRBD 2A peak 0.086 at 13.4 Hz (the 30 km/h entry of Table 6).
    "abstract_peak": (30, "mre_2A", 0.086, 13.4),
    # Abstract / Sec. 3.5: "efficiencies" at 20 km/h.
    "efficiency_pct": {"mre_1A": 51.4, "mre_2A": 39.3},
    # Sec. 3.3: the response is "stable" from 12 s on.
    "stable_from_s": 12,
    # Sec. 3.5 text: the PSD rises up to about 1 Hz, then falls.
    "psd_rise_to_hz": 1,
    # Sec. 3.6 text: the natural frequency that WOMRBD and MRBD 1A share.
    "shared_mode_hz": 12.7,
    # Sec. 2.1: road amplitude A [m] and wavelength [m] (Sec. 3.2 uses A = 35 mm).
    "sec21_road": (0.005, 0.3),
    # Fig. 4: the GA's final fitness, 1 A and 2 A.
    "ga_fitness": (224.265, 121.212),
}

# ---------------------------------------------------------------------------
# The same numbers as the prose quotes them: taken from the tables above, never retyped
# ---------------------------------------------------------------------------

#: The excitation frequencies at 10, 20, 30 km/h [Hz].
EXCITATION_HZ = tuple(PAPER["excitation_hz"].values())
#: Sec. 3.3's "stable" accelerations, smallest and largest [m/s^2].
STEADY_ACC_RANGE = (min(PAPER["steady_acc"].values()), max(PAPER["steady_acc"].values()))
#: Table 4, the MRE mounts: the smallest and largest |F| [N] and |v| [m/s] of its peaks.
TABLE4_MRE_FORCE_RANGE = (
    min(abs(p[1]) for (_, cfg), pts in TABLE4_PAPER.items() if cfg != "bolted" for p in pts),
    max(abs(p[1]) for (_, cfg), pts in TABLE4_PAPER.items() if cfg != "bolted" for p in pts),
)
TABLE4_MRE_VELOCITY_RANGE = (
    min(abs(p[0]) for (_, cfg), pts in TABLE4_PAPER.items() if cfg != "bolted" for p in pts),
    max(abs(p[0]) for (_, cfg), pts in TABLE4_PAPER.items() if cfg != "bolted" for p in pts),
)
#: Table 5's PSD peak frequencies, each once, ascending [Hz].
TABLE5_PEAK_FREQUENCIES = tuple(sorted({f for _, f, _ in TABLE5_PAPER.values()}))


def table6_at(speed, config, f_hz):
    """Table 6's T at `f_hz` for (speed, config)."""
    return next(T for T, f in TABLE6_PAPER[(speed, config)] if f == f_hz)


def minus(x):
    """x as printed, with a typographic minus sign."""
    return f"{x:g}".replace("-", "\N{MINUS SIGN}")
