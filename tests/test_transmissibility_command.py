"""mrbd-transmissibility (mrbd.transmissibility_plot): the figure and the CSV it writes, the CSV's
numbers against independent facts of the linear analysis, its input checks, and --source rust
against the Python reference."""

import csv
import math

import numpy as np
import pytest

from conftest import ROOT
from mrbd import reference as rm
from mrbd import transmissibility_plot as tp

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
LINEAR_TOOL = ROOT / "target" / "release" / "mrbd-linear"


def run(tmp_path, *args, name="t"):
    out, table = tmp_path / f"{name}.png", tmp_path / f"{name}.csv"
    assert tp.main([*args, "--out", str(out), "--csv", str(table)]) == 0
    with open(table, newline="") as fh:
        rows = list(csv.reader(fh))
    columns = {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}
    return out, columns


@pytest.fixture(scope="module")
def default_run(tmp_path_factory):
    """The default configurations (bolted, MRE 0/1/2 A at 20 km/h) from 0.01 Hz."""
    return run(tmp_path_factory.mktemp("transmissibility"), "--f-min", "0.01", "--points", "1000")


def test_the_figure_is_a_real_png(default_run):
    out, _ = default_run
    data = out.read_bytes()
    assert data.startswith(PNG_SIGNATURE)
    assert len(data) > 30_000, len(data)  # measured: 98 kB (four curves, legend, band)


def test_the_csv_names_every_configuration_with_its_unit(default_run):
    _, columns = default_run
    assert list(columns) == [
        "frequency [Hz]",
        "T_b bolted [-]",
        "T_b MRE 0 A [-]",
        "T_b MRE 1 A [-]",
        "T_b MRE 2 A [-]",
    ]
    f = columns["frequency [Hz]"]
    assert len(f) == 1000 and f[0] == pytest.approx(0.01) and f[-1] == pytest.approx(30.0)
    assert np.allclose(np.diff(np.log(f)), math.log(3000.0) / 999)  # log-spaced


def test_slow_road_is_followed_by_the_whole_car(default_run):
    """|T_b| -> 1/sqrt(2) as f -> 0: each wheel sees a unit road, the pack moves with it."""
    _, columns = default_run
    for name, t_b in columns.items():
        if name != "frequency [Hz]":
            # Measured at 0.01 Hz: 1.23e-4 (bolted) to 1.33e-4 (MRE 0 A) above 1/sqrt(2).
            assert abs(t_b[0] - 1.0 / math.sqrt(2.0)) < 1e-3, (name, t_b[0])


def test_bolted_peak_is_the_chassis_bounce(default_run):
    """The bolted pack's resonance is mode 1, the chassis bounce, at its damped frequency
    f_n sqrt(1 - zeta^2) (the undamped 0.760 Hz lies 2.7 % above the peak)."""
    _, columns = default_run
    f, t_b = columns["frequency [Hz]"], columns["T_b bolted [-]"]
    f_n, zeta, _ = rm.modal_analysis(mount="bolted")
    f_bounce = f_n[0] * math.sqrt(1.0 - zeta[0] ** 2)
    f_peak = f[np.argmax(t_b)]
    # Measured: the peak 0.7361 Hz on this grid, 0.98 % below 0.7434 Hz (0.64 % on a fine grid).
    assert abs(f_peak / f_bounce - 1.0) < 0.02, (f_peak, f_bounce)


def test_the_mre_curve_is_the_reference_transmissibility(default_run):
    _, columns = default_run
    f = columns["frequency [Hz]"]
    direct = rm.transmissibility(f, 20.0 / 3.6, mount="mre", current=2.0, parameter_set="optimized")
    # Measured: 0 (the CSV holds repr() of each float).
    assert np.max(np.abs(columns["T_b MRE 2 A [-]"] / direct - 1.0)) < 1e-12


def test_speed_and_parameter_set_reach_the_curve(tmp_path):
    _, columns = run(
        tmp_path,
        "--config",
        "mre",
        "--current",
        "1.5",
        "--speed",
        "30",
        "--parameter-set",
        "yu2016",
        "--f-min",
        "1",
        "--f-max",
        "20",
        "--points",
        "50",
    )
    direct = rm.transmissibility(
        columns["frequency [Hz]"], 30.0 / 3.6, mount="mre", current=1.5, parameter_set="yu2016"
    )
    assert list(columns) == ["frequency [Hz]", "T_b MRE 1.5 A [-]"]
    assert np.max(np.abs(columns["T_b MRE 1.5 A [-]"] / direct - 1.0)) < 1e-12


@pytest.mark.parametrize(
    "args,message",
    [
        (["--current", "2.5"], "outside the valid range [0, 2] A"),
        (["--current", "-0.1"], "outside the valid range [0, 2] A"),
        (["--f-min", "10", "--f-max", "5"], "must be below --f-max"),
        (["--config", "rubber"], "invalid choice: 'rubber'"),
        (["--config", "bolted", "--current", "1"], "add --config mre"),
        (["--speed", "0"], "--speed must be a positive"),
    ],
)
def test_bad_input_is_refused_with_a_clear_message(tmp_path, capsys, args, message):
    with pytest.raises(SystemExit) as e:
        tp.main([*args, "--out", str(tmp_path / "x.png")])
    assert e.value.code == 2
    assert message in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_a_missing_rust_tool_is_named(tmp_path, capsys):
    missing = tmp_path / "no-such-mrbd-linear"
    assert tp.main(["--source", "rust", "--mrbd-linear", str(missing), "--out", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert str(missing) in err and tp.BUILD_COMMAND in err


@pytest.mark.skipif(not LINEAR_TOOL.is_file(), reason=f"{LINEAR_TOOL} is not built ({tp.BUILD_COMMAND})")
def test_rust_source_equals_the_python_reference(tmp_path, monkeypatch):
    """mrbd-linear (the FMU's model code) against the independent reference on the same grid,
    asked in three calls of 25, 25 and 10 frequencies."""
    monkeypatch.setattr(tp, "_FREQUENCIES_PER_CALL", 25)
    _, rust = run(
        tmp_path,
        "--source",
        "rust",
        "--mrbd-linear",
        str(LINEAR_TOOL),
        "--current",
        "0",
        "2",
        "--parameter-set",
        "paper_units",
        "--points",
        "60",
    )
    f = rust["frequency [Hz]"]
    assert np.array_equal(f, np.geomspace(0.5, 30.0, 60))
    assert list(rust)[1:] == ["T_b bolted [-]", "T_b MRE 0 A [-]", "T_b MRE 2 A [-]"]
    for (mount, current), name in zip(
        [("bolted", 0.0), ("mre", 0.0), ("mre", 2.0)], list(rust)[1:], strict=True
    ):
        direct = rm.transmissibility(f, 20.0 / 3.6, mount=mount, current=current, parameter_set="paper_units")
        # Measured: at most 1.0e-15 (relative).
        assert np.max(np.abs(rust[name] / direct - 1.0)) < 1e-12, name
