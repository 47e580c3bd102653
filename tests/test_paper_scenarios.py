"""The main job (mrbd-paper-scenarios, mrbd_validation.paper.scenarios) on a short window: every file
it promises is written, and its summary agrees with the data it wrote."""

import csv

import numpy as np
import pytest

from mrbd_validation.paper import scenarios as paper_scenarios


@pytest.fixture(scope="module")
def job(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("scenarios")
    code = paper_scenarios.main(["--fmu", str(fmu_path), "--out", str(out), "--stop-time", "3"])
    assert code == 0
    return out


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    return {h.split(" [")[0]: data[:, i] for i, h in enumerate(header)}, header


def test_nine_csvs_a_summary_and_figures_are_written(job, model_description):
    names = sorted(p.name for p in job.glob("*.csv"))
    expected = sorted(f"{k}kmh_{c}.csv" for k in (10, 20, 30) for c in ("bolted", "mre_1A", "mre_2A"))
    assert names == sorted(expected + ["summary.csv"])
    assert list(job.glob("*.png"))
    data, header = read_csv(job / "20kmh_mre_2A.csv")
    assert header[0] == "time [s]"
    for v in model_description.modelVariables:
        if v.causality == "output":
            assert f"{v.name} [{v.unit or '1'}]" in header
    assert data["time"][-1] == pytest.approx(3.0, rel=1e-12) and len(data["time"]) == 3001


def test_summary_agrees_with_the_written_data(job):
    with open(job / "summary.csv", newline="") as f:
        summary = {row["scenario"]: row for row in csv.DictReader(f)}
    assert len(summary) == 9
    data, _ = read_csv(job / "30kmh_mre_1A.csv")
    row = summary["30kmh_mre_1A"]
    # Measured: equal.
    assert float(row["p2p battery.z [mm]"]) == pytest.approx(np.ptp(data["battery.z"]) * 1e3, rel=1e-12)
    # The dissipated energy is the FMU's own integral; check it against the
    # trapezoidal integral of the dissipated power it reports.
    energy = np.trapezoid(data["mount.power"], data["time"])
    # Measured: 3.4e-7 (relative).
    assert float(row["mount.energy end [J]"]) == pytest.approx(energy, rel=4e-6)
    assert float(row["mount.energy end [J]"]) > 1.0
    assert float(summary["30kmh_bolted"]["mount.energy end [J]"]) == 0.0
