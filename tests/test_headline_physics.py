"""The README's headline ("What the physics says"): with Table 1 in its
physical units the MRE mounts do not reduce the battery's motion at the
paper's speeds (1.39-4.17 Hz), they isolate it only above a crossover
frequency (about 6 Hz at 1 A, 8 Hz at 2 A), and the paper's reductions
appear only with paper_units.

The sign comes from the FMU's time response (20 s, as in the validation
report); the crossover from the FMU's linear model (mrbd-linear, Rust) and,
independently, from mrbd.reference's.
"""

import csv
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from scipy.optimize import brentq

from conftest import ROOT
from mrbd import reference

SPEEDS_KMH = (10, 20, 30)
WAVELENGTH = 2.0  # m, the road's default: f = v / wavelength
BOLTED, MRE = 1, 2
SET = {"optimized": 1, "paper_units": 3}


def battery_peak_to_peak(fmu_path, kmh, mount, current=2.0, parameter_set="optimized"):
    result = simulate_fmu(
        str(fmu_path),
        stop_time=20.0,
        output_interval=1e-3,
        output=["battery.z"],
        start_values={
            "speed": kmh / 3.6,
            "mount": mount,
            "current": current,
            "mre.parameterSet": SET[parameter_set],
        },
    )
    return float(np.ptp(result["battery.z"]))


@pytest.fixture(scope="module")
def changes(fmu_path):
    """{(parameter set, km/h, current): change of the peak-to-peak battery
    displacement against the bolted pack, as a fraction}."""
    out = {}
    for kmh in SPEEDS_KMH:
        bolted = battery_peak_to_peak(fmu_path, kmh, BOLTED)
        for parameter_set in SET:
            for current in (1.0, 2.0):
                mre = battery_peak_to_peak(fmu_path, kmh, MRE, current, parameter_set)
                out[(parameter_set, kmh, current)] = mre / bolted - 1
    print({k: f"{100 * v:+.1f} %" for k, v in out.items()})
    return out


def test_mre_mounts_do_not_reduce_battery_motion_at_the_papers_speeds(changes):
    # Measured: +3.1 % (10 km/h, 2 A) to +26.5 % (30 km/h, 1 A).
    for kmh in SPEEDS_KMH:
        for current in (1.0, 2.0):
            assert changes[("optimized", kmh, current)] > 0.01, (kmh, current)


def test_the_papers_reductions_appear_only_with_paper_units(changes):
    # Measured over 20 s: -83.4 % (30 km/h, 2 A) to -90.5 % (10 km/h, 1 A); the
    # paper claims up to -94.88 %.
    for kmh in SPEEDS_KMH:
        for current in (1.0, 2.0):
            assert changes[("paper_units", kmh, current)] < -0.8, (kmh, current)


def rust_ratio(frequencies, kmh, current):
    """T_b(MRE at current) / T_b(bolted) from mrbd-linear at the given frequencies."""
    values = {}
    for mount in ("mre", "bolted"):
        out = ROOT / "target" / f"tb_headline_{mount}.csv"
        subprocess.run(
            [
                "cargo",
                "run",
                "--release",
                "--quiet",
                "-p",
                "mrbd-fmu",
                "--bin",
                "mrbd-linear",
                "--",
                "--mount",
                mount,
                "--current",
                str(current),
                "--speed-kmh",
                str(kmh),
                "--frequencies",
                ",".join(f"{f:.6f}" for f in frequencies),
                "--csv",
                str(out),
            ],
            cwd=ROOT,
            check=True,
            capture_output=True,
        )
        with open(out, newline="") as fh:
            values[mount] = np.array([float(r["road_transmissibility [1]"]) for r in csv.DictReader(fh)])
    return values["mre"] / values["bolted"]


def reference_ratio(f, kmh, current):
    v = kmh / 3.6
    return reference.transmissibility(f, v, mount="mre", current=current) / reference.transmissibility(
        f, v, mount="bolted"
    )


# Measured crossovers (mrbd.reference, brentq): 1 A 5.949 / 6.032 / 6.034 Hz,
# 2 A 8.242 / 8.182 / 8.119 Hz at 10 / 20 / 30 km/h.
@pytest.mark.parametrize("current,low,high", [(1.0, 5.5, 6.5), (2.0, 7.5, 8.7)])
def test_isolation_starts_at_the_crossover_frequency(current, low, high):
    grid = np.round(np.arange(low, high, 1e-3), 6)
    for kmh in SPEEDS_KMH:
        crossover = brentq(lambda f, kmh=kmh: reference_ratio(f, kmh, current) - 1, low, high, xtol=1e-9)
        ratio = rust_ratio(grid, kmh, current)
        # The FMU's linear model crosses where the reference does, within the grid's 1 mHz ...
        below = grid[ratio < 1]
        assert (
            below.size
            and np.all(ratio[grid > crossover + 1e-3] < 1)
            and np.all(ratio[grid < crossover - 1e-3] > 1)
        )
        assert abs(below.min() - crossover) <= 1e-3, (kmh, current, below.min(), crossover)
        # ... the README's figures (6.0 Hz at 1 A, 8.1-8.2 Hz at 2 A, within 0.1 Hz) ...
        assert abs(crossover - (6.0 if current == 1.0 else 8.18)) < 0.1, crossover
        # ... and the mounts amplify at the excitation frequency of each speed (1.05-1.53 measured).
        f_excitation = kmh / 3.6 / WAVELENGTH
        assert reference_ratio(f_excitation, kmh, current) > 1.02
        assert rust_ratio([f_excitation], kmh, current)[0] > 1.02


def test_paper_units_would_let_the_pack_sag_about_4_m():
    """README and the FMU's warning: read as SI, Table 1's pads carry the
    pack's weight (200 kg on two mounts of two pads) only 3.9 m (1 A) to
    4.8 m (2 A) down; in the physical units a thousandth of that (3.9 mm at 1 A)."""
    weight = reference.vehicle_params()["m_b"] * 9.81

    def sag(parameter_set, current, most):
        pad = reference.mre_params(parameter_set, current)
        return brentq(lambda d: 4 * reference.mre_pad_force(d, 0.0, pad) - weight, 0.0, most, xtol=1e-12)

    assert sag("paper_units", 1.0, 10.0) == pytest.approx(3.93, abs=0.005)
    assert sag("paper_units", 2.0, 10.0) == pytest.approx(4.82, abs=0.005)
    assert sag("optimized", 1.0, 0.01) == pytest.approx(3.93e-3, abs=5e-6)


# Measured (mrbd.reference): 2.131 and 4.244 Hz at 1 A, 2.905 and 5.771 Hz at 2 A;
# the bound is the README's rounding to 0.01 Hz.
@pytest.mark.parametrize("current,expected", [(1.0, (2.13, 4.24)), (2.0, (2.91, 5.77))])
def test_the_battery_mount_modes_sit_at_2_to_6_hz(current, expected):
    """README: the two modes the MRE mounts add to the bolted car's (the pack
    bouncing and pitching on its mounts)."""
    f_mre, _, _ = reference.modal_analysis("mre", current, "optimized")
    f_bolted, _, _ = reference.modal_analysis("bolted", current, "optimized")
    added = [float(f) for f in f_mre if np.min(np.abs(f_bolted - f)) > 0.05]
    assert added == pytest.approx(expected, abs=0.005)
