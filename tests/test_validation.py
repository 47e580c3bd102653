"""The paper-comparison code (mrbd.signal_analysis, mrbd_validation.paper.reproduction,
mrbd_validation.report): Table 3, the signal-analysis functions on signals with a known
answer, short FMU runs in both unit readings, and the report end to end."""

import math
import re

import numpy as np
import pytest
from fmpy import simulate_fmu

from mrbd import reference as rm
from mrbd import signal_analysis as sa
from mrbd_validation.paper import data, runs
from mrbd_validation.report import main as report

# ---------------------------------------------------------------------------
# Table 3 (docs/mre-mount.md, docs/paper-differences.md)
# ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def table3():
    return {r["name"]: r for r in runs.table3()}


@pytest.mark.parametrize("name", list(data.TABLE3_PAPER))
def test_table3_loop_area_within_half_a_percent(table3, name):
    r = table3[name]
    printed = data.TABLE3_PAPER[name][2]
    assert r["area"] == pytest.approx(printed, rel=5e-3)
    # The sampled loop integral is the analytic pi*c0*omega*X^2 (sinh term elastic).
    assert r["area"] == pytest.approx(r["area_analytic"], rel=1e-6)


@pytest.mark.parametrize("name", list(data.TABLE3_PAPER))
def test_table3_peak_force_residual_stays_in_the_known_band(table3, name):
    """Regression check of the unexplained residual (docs/paper-differences.md):
    on the offset-free amplitude (F_max - F_min)/2 the model is 2-5 % below the
    printed loop; each printed extreme is 1.5-6 % above the model's."""
    r = table3[name]
    pmin, pmax, _ = data.TABLE3_PAPER[name]
    amplitude_residual = 100 * (1 - (r["F_max"] - r["F_min"]) / (pmax - pmin))
    assert 2.0 <= amplitude_residual <= 5.0
    assert 1.5 <= -r["F_max_err_pct"] <= 6.0
    assert 1.5 <= -r["F_min_err_pct"] <= 6.0
    assert r["F_max"] == pytest.approx(-r["F_min"], rel=1e-12)  # the model's loop is symmetric


def test_table3_si_reading_is_a_thousand_times_smaller(table3):
    for r in table3.values():
        assert r["si_literal"]["area"] == pytest.approx(r["area"] / 1000, rel=1e-12)
        assert abs(r["si_literal"]["F_max"]) < 0.2


# ---------------------------------------------------------------------------
# signal_analysis on signals with a known answer
# ---------------------------------------------------------------------------

FS = 1000.0


def _sine(amplitude=0.3, f=2.5, seconds=20.0, offset=0.0):
    t = np.arange(int(seconds * FS) + 1) / FS
    return t, offset + amplitude * np.sin(2 * np.pi * f * t)


def test_welch_psd_integrates_to_the_variance_of_a_sine():
    t, x = _sine(amplitude=0.3, f=2.5, offset=1.0)
    f, S = sa.psd(x, sa.sample_rate(t))
    assert f[1] - f[0] == pytest.approx(FS / sa.WELCH_NPERSEG, rel=1e-12)
    # Mean removed; the mean square of A sin is A^2/2.
    # Measured: 3.1e-4 (relative).
    assert sa.band_integral(f, S) == pytest.approx(0.3**2 / 2, rel=3e-3)
    peak = sa.psd_peak(f, S)
    assert abs(peak["f_hz"] - 2.5) <= FS / sa.WELCH_NPERSEG
    assert peak["db"] == pytest.approx(10 * math.log10(peak["value"]), rel=1e-12)


def test_welch_psd_of_white_noise_is_flat_at_variance_over_nyquist():
    rng = np.random.default_rng(1)
    x = rng.normal(0.0, 2.0, 200_000)
    f, S = sa.psd(x, FS)
    assert np.median(S[1:-1]) == pytest.approx(4.0 / (FS / 2), rel=0.05)
    assert sa.band_integral(f, S) == pytest.approx(np.var(x), rel=0.02)


def test_short_record_uses_one_segment():
    t, x = _sine(seconds=1.0)
    f, _ = sa.psd(x, FS)
    assert f.size == x.size // 2 + 1


def test_dissipated_energy_of_a_known_power():
    t = np.arange(10001) / FS  # 10 s, whole periods of sin^2 at 1 Hz
    p0 = 3.0
    power = p0 * np.sin(2 * np.pi * 0.5 * t) ** 2  # mean p0/2
    e = sa.cumulative_energy(t, power)
    # Measured: 5.8e-15 (rounding).
    assert e[0] == 0.0 and e[-1] == pytest.approx(p0 * 10 / 2, rel=1e-12)
    d = sa.dissipated_energy(t, power=power, energy=e + 7.0)
    assert d["fmu"] == pytest.approx(15.0, rel=1e-12)  # end minus start
    assert d["trapezoid"] == pytest.approx(15.0, rel=1e-12)
    assert d["value"] == d["fmu"]


def test_energy_balance_units_and_mixed_difference():
    t, a = _sine(amplitude=2.0, f=4.0)
    power = np.full(t.size, 0.5)
    eb = sa.energy_balance(t, a, power=power)
    # Measured: 2.2e-4 (relative).
    assert eb["E_total"] == pytest.approx(2.0, rel=2.5e-3)  # A^2/2 in (m/s^2)^2
    assert eb["E_dis"] == pytest.approx(0.5 * t[-1], rel=1e-12)  # J
    assert eb["E_trans"] == pytest.approx(eb["E_total"] - eb["E_dis"], rel=1e-12)
    assert eb["units"]["E_dis"] == "J"
    assert "not a physical quantity" in eb["units"]["E_trans"]


def test_force_velocity_peaks_of_a_known_loop():
    t = np.linspace(0, 1, 1001)
    v = 0.2 * np.cos(2 * np.pi * t)
    F = 50 * np.cos(2 * np.pi * t) + 10 * np.sin(2 * np.pi * t)
    pk = sa.force_velocity_peaks(v, F)
    fmax = math.hypot(50, 10)
    assert pk["restore"][1] == pytest.approx(fmax, rel=1e-4)
    assert pk["compress"][1] == pytest.approx(-fmax, rel=1e-4)
    phase = math.atan2(10, 50)  # F peaks where 2*pi*t = phase
    assert pk["restore"][0] == pytest.approx(0.2 * math.cos(phase), rel=1e-3)


def test_transmissibility_peaks_of_a_single_resonance():
    f = np.geomspace(0.1, 50, 2000)
    fn, zeta = 3.0, 0.05
    r = f / fn
    T = np.sqrt((1 + (2 * zeta * r) ** 2) / ((1 - r * r) ** 2 + (2 * zeta * r) ** 2))
    pk = sa.transmissibility_peaks(f, T)
    low, med = pk["0.1-10 Hz"], pk["10-50 Hz"]
    assert len(low["peaks"]) == 1 and low["peaks"][0][0] == pytest.approx(fn, rel=0.01)
    assert low["peaks"][0][1] == pytest.approx(1 / (2 * zeta), rel=0.03)
    assert med["peaks"] == [] and med["max_at_edge"] and med["max"][0] == pytest.approx(10, rel=0.01)


def test_steady_window_and_reduction():
    t = np.linspace(0, 20, 2001)
    x = np.where(t < 12, 5.0, 1.0) * np.sin(t)
    # Measured: 7.7e-7.
    assert sa.steady_amplitude(t, x) == pytest.approx(1.0, abs=1e-5)
    assert sa.peak_to_peak_reduction(10.0, 0.512) == pytest.approx(94.88, rel=1e-12)


# ---------------------------------------------------------------------------
# The FMU in both unit readings (short runs)
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("reading", data.UNIT_READINGS)
def test_short_runs_complete_in_both_unit_readings(fmu_path, reading):
    sim = runs.simulate_all(fmu_path, reading, stop_time=2.0, output_interval=1e-3)
    assert len(sim["runs"]) == 9
    analysis = runs.analyse_runs(sim)
    for key, a in analysis.items():
        assert a["t_end"] == pytest.approx(2.0, rel=1e-12)
        assert math.isfinite(a["ptp_z"]) and a["ptp_z"] > 0
        e = a["energy"]
        if key[1] == "bolted":
            assert e["E_dis"] == 0.0
        else:
            # Measured: 2.4e-6 (relative).
            assert e["E_dis"] > 0 and e["E_dis"] == pytest.approx(e["E_dis_trapezoid"], rel=2.5e-5)
    warned = any("paper_units" in m for m in sim["messages"])
    assert warned == (reading == "paper_units")


def test_fmu_modes_equal_the_reference(fmu_path):
    modes = runs.fmu_modes(fmu_path, "optimized")
    assert modes is not None, "the FMU has no modes.frequency[i] calculated parameters"
    for cfg in data.CONFIGS:
        mount, cur = runs.mount_current(cfg)
        f_ref, z_ref, _ = rm.modal_analysis(mount, cur, "optimized")
        n = len(f_ref)
        # Measured: 4.9e-13 at worst (relative).
        np.testing.assert_allclose(modes[cfg][0][:n], f_ref, rtol=5e-12)
        np.testing.assert_allclose(modes[cfg][1][:n], z_ref, rtol=5e-12)
        assert np.all(modes[cfg][0][n:] == 0.0)


# ---------------------------------------------------------------------------
# The report end to end
# ---------------------------------------------------------------------------


def test_report_end_to_end_on_a_short_run(fmu_path, tmp_path, capsys):
    argv = ["--fmu", str(fmu_path), "--out", str(tmp_path), "--stop-time", "2", "--long-drive", "2"]
    assert report.main(argv) == 0
    printed = capsys.readouterr().out
    assert re.search(r"\[report 1/\d+\]", printed) and "report.md" in printed
    md = (tmp_path / "report.md").read_text(encoding="utf-8")
    html = (tmp_path / "validation.html").read_text(encoding="utf-8")
    assert md.startswith("# MRBDHalfCar: validation against the paper")
    assert "## Summary" in md and "## Comparison table" in md and "## Modes" in md
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    # The mrbd-sweep section adds its figures only where the example study was run.
    paper_figures = [name for name in images if not name.startswith(("sweep_", "control_", "road_"))]
    assert len(paper_figures) == 12
    assert "## Roads engineers use: ISO 8608 and a bump" in md and "road_iso8608_psd.png" in images
    assert "## Long drives: the adaptation laws over 2 s" in md
    assert (
        "## Semi-active controller (Sec. 2.6, docs/controller.md)" in md
        and "control_comparison.png" in images
    )
    for name in images:
        assert "/" not in name and (tmp_path / name).is_file()
    # Self-contained HTML: every image is a data URI, nothing is fetched.
    srcs = re.findall(r'<img[^>]* src="([^"]+)"', html)
    assert len(srcs) == len(images) and all(s.startswith("data:image/png;base64,") for s in srcs)
    assert not re.search(r'(src|href)="(https?:|file:)', html)
    # The paper's figures are quoted beside the FMU's ...
    for value in ("94.88", "51.4", "0.086", "2249.9"):
        assert value in md
    # ... and the FMU's are its own: the 30 km/h MRBD 1A row of the
    # peak-to-peak table (optimized set) against runs of the FMU made here.
    ptp = {}
    for mount, values in (("bolted", {"mount": 1}), ("mre", {"mount": 2, "current": 1.0})):
        r = simulate_fmu(
            str(fmu_path),
            stop_time=2.0,
            output_interval=1e-3,
            output=["battery.z"],
            start_values={"speed": 30 / 3.6, **values},
        )
        ptp[mount] = 1e3 * float(np.ptp(r["battery.z"]))
    row = re.search(r"^\| 30 km/h \| MRBD 1A \| ([0-9.]+) \| ([+-][0-9.]+) % \|", md, re.M)
    assert row, "no 30 km/h MRBD 1A row in the peak-to-peak table"
    # The table rounds to 5 digits and 0.1 %.
    assert float(row[1]) == pytest.approx(ptp["mre"], rel=1e-4)
    assert float(row[2]) == pytest.approx(100 * (ptp["mre"] / ptp["bolted"] - 1), abs=0.051)
