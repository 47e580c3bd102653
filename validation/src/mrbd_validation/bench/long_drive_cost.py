"""The CPU per simulated second of the semi-active car over a long drive, per 100 s
window (mrbd_validation.long_drive): the default sine road at 20 km/h, 1 200 s, the
paper's adaptation law and the leakage, and the passive 2 A car for scale. Target: the
leakage's windows within 1.5x of each other (constant cost); the paper's law is reported.

Usage: python -m mrbd_validation.bench.long_drive_cost [--out target/bench] [--fmu PATH] [--stop-time S]
Writes OUT/long_drive_cost.json for mrbd_validation.bench.table.
"""

import argparse
import json
import time
from pathlib import Path

from mrbd import paths
from mrbd_validation import long_drive as ld

RUNS = {
    "paper": {"mount": 2, "control.mode": 2, "control.adaptation": ld.PAPER},
    "leakage": {"mount": 2, "control.mode": 2, "control.adaptation": ld.LEAKAGE},
    "passive 2 A": {"mount": 2, "current": 2.0},
}
SPREAD_MAX = 1.5


def measure(fmu, stop_time=ld.STOP_TIME, log=print):
    """{name: [CPU per simulated second of each window]}."""
    out = {}
    road = ld.ROADS["sine 20 km/h"]
    for name, config in RUNS.items():
        t0 = time.perf_counter()
        d = ld.drive(fmu, {**road, **config}, stop_time=stop_time, instance_name=f"cost-{name}")
        out[name] = [w["cpu_s"] / (w["end"] - w["start"]) for w in d.windows]
        log(
            f"  {name}: {stop_time:g} s in {time.perf_counter() - t0:.1f} s wall; CPU/s per window "
            + " ".join(f"{c * 1e3:.1f}" for c in out[name])
            + " ms"
        )
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=paths.target_dir() / "bench")
    p.add_argument("--fmu", type=Path, default=paths.target_dir() / "fmu" / "MRBDHalfCar.fmu")
    p.add_argument("--stop-time", type=float, default=ld.STOP_TIME)
    args = p.parse_args()
    per_window = measure(args.fmu, args.stop_time)
    result = {
        "stop_time": args.stop_time,
        "window": ld.WINDOW,
        "cpu_per_simulated_s": per_window,
        "spread": {k: max(v) / min(v) for k, v in per_window.items()},
        "spread_max": SPREAD_MAX,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "long_drive_cost.json").write_text(json.dumps(result, indent=1))
    print(json.dumps(result["spread"]))


if __name__ == "__main__":
    main()
