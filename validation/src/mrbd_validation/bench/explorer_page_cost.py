"""The explorer page's simulation time: 20 s at 1 ms output in the page, in headless Chromium,
for each kind of configuration (the time the page itself shows, performance.now() around the
WebAssembly run and the copy of its results). Target: <= 0.2 s for each.

Usage: python -m mrbd_validation.bench.explorer_page_cost [--out target/bench] [--fmu PATH] [--repeat N]
Writes OUT/explorer_page_cost.json for mrbd_validation.bench.table.
"""

import argparse
import json
import tempfile
import zipfile
from pathlib import Path

from mrbd import paths
from mrbd_validation.explorer_page import Explorer
from mrbd_validation.headless_chromium import HeadlessChromium, find_chromium

TARGET_S = 0.2
SINE = {"road-profile": "1", "road-amplitude": "35", "road-wavelength": "2"}
CONFIGURATIONS = {
    "MRE 2 A, sine, 20 km/h": {"config": "mre", "current": "2", "speed": "20", **SINE},
    "bolted, sine, 20 km/h": {"config": "bolted", "speed": "20", **SINE},
    "MRE 2 A, ISO 8608 class C, 60 km/h": {
        "config": "mre",
        "current": "2",
        "speed": "60",
        "road-profile": "2",
        "road-iso-class": "3",
        "road-iso-seed": "1",
    },
    "MRE 2 A, bump 50 mm x 0.8 m, 20 km/h": {
        "config": "mre",
        "current": "2",
        "speed": "20",
        "road-profile": "3",
        "road-bump-height": "50",
        "road-bump-length": "0.8",
    },
    "semi-active, sine, 20 km/h": {"config": "semiActive", "speed": "20", **SINE},
}
RUN_AND_READ = "explorer.run(), Number(document.getElementById('fig-simulation-time').dataset.value)"


def measure(fmu, repeat=5, log=print):
    """{configuration: [seconds of each run]}: the page opened from the FMU's documentation/explorer/."""
    if find_chromium() is None:
        raise SystemExit("chromium is not installed (as root: bash tests/install_chromium.sh)")
    with tempfile.TemporaryDirectory() as tmp:
        with zipfile.ZipFile(fmu) as archive:
            members = [n for n in archive.namelist() if n.startswith("documentation/explorer/")]
            if not members:
                raise SystemExit(f"{fmu} has no documentation/explorer/ (packaged without the wasm target)")
            archive.extractall(tmp, members)
        url = (Path(tmp) / "documentation" / "explorer" / "index.html").as_uri()
        out = {}
        with HeadlessChromium() as browser:
            page = Explorer(browser, url)
            for name, controls in CONFIGURATIONS.items():
                page.apply({**controls, "stop-time": "20"})
                out[name] = [page.page.evaluate(RUN_AND_READ) for _ in range(repeat)]
                log(f"  {name}: " + " ".join(f"{s * 1e3:.0f}" for s in out[name]) + " ms")
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=paths.target_dir() / "bench")
    p.add_argument("--fmu", type=Path, default=paths.target_dir() / "fmu" / "MRBDHalfCar.fmu")
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args()
    seconds = measure(args.fmu, args.repeat)
    result = {"seconds": seconds, "best": {k: min(v) for k, v in seconds.items()}, "target_s": TARGET_S}
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "explorer_page_cost.json").write_text(json.dumps(result, indent=1))
    print(json.dumps(result["best"]))


if __name__ == "__main__":
    main()
