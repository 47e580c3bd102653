"""The Rust linear analysis (mrbd-linear) against the FMU itself: at a
small road amplitude the steady-state battery amplitude of a time
simulation equals the transmissibility T_b(f)."""

import csv
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ROOT

AMPLITUDE = 1e-4  # m: small enough for the sinh term to be nearly linear
SPEED = 20 / 3.6  # m/s; the wavelength sets the frequency f = v / lambda


def rust_transmissibility(frequencies, mount):
    out = ROOT / "target" / f"tb_{mount}.csv"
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
            "--speed-kmh",
            "20",
            "--frequencies",
            ",".join(map(str, frequencies)),
            "--csv",
            str(out),
        ],
        cwd=ROOT,
        check=True,
        capture_output=True,
    )
    with open(out, newline="") as f:
        rows = list(csv.DictReader(f))
    return {float(r["frequency [Hz]"]): float(r["road_transmissibility [1]"]) for r in rows}


def steady_state_transmissibility(fmu_path, f, mount_value):
    """Amplitude of battery.z over whole periods after the transient, / (A·√2)."""
    period = 1 / f
    settle = np.ceil(15 / period) * period
    n_periods = int(np.ceil(3 / period))
    stop = settle + n_periods * period
    step = period / 200
    result = simulate_fmu(
        str(fmu_path),
        stop_time=stop,
        output_interval=step,
        output=["battery.z"],
        start_values={
            "speed": SPEED,
            "road.wavelength": SPEED / f,
            "road.amplitude": AMPLITUDE,
            "mount": mount_value,
        },
    )
    t, z = result["time"], result["battery.z"]
    window = t > settle + step / 2
    t, z = t[window], z[window]
    assert len(t) == n_periods * 200
    a = 2 * np.mean(z * np.sin(2 * np.pi * f * t))
    b = 2 * np.mean(z * np.cos(2 * np.pi * f * t))
    return np.hypot(a, b) / AMPLITUDE / np.sqrt(2)


@pytest.mark.parametrize("mount,mount_value", [("mre", 2), ("bolted", 1)])
def test_time_response_at_small_amplitude_equals_the_transmissibility(fmu_path, mount, mount_value):
    frequencies = [2.0, 8.0, 20.0]
    predicted = rust_transmissibility(frequencies, mount)
    for f in frequencies:
        measured = steady_state_transmissibility(fmu_path, f, mount_value)
        error = abs(measured - predicted[f]) / predicted[f]
        print(
            f"{mount} {f} Hz: T_b = {predicted[f]:.6f} (linear), {measured:.6f} (FMU), rel. error {error:.1e}"
        )
        # Measured: at most 2.7e-6 (MRE, 8 Hz: the sinh term is not quite linear at 0.1 mm).
        assert error < 3e-5, f"{f} Hz: {measured} vs {predicted[f]}"
