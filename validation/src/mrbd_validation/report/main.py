"""The validation report: the paper's results compared with the MRBDHalfCar FMU.

Writes <out>/report.md (PNG figures beside it, referenced relatively) and
<out>/validation.html (the same report, self-contained: the PNGs are embedded
as base64 data URIs, so it can ship inside the .fmu as documentation/).
Prints one progress line per step.

Run:  mrbd-report [--stop-time 20] [--out validation/out]   (in a checkout: it builds mrbd-linear)
Build the FMU first: cargo run --release -p packaging (validation/run_validation.sh
does everything). Nothing is tuned to the paper; see mrbd_validation.paper.

The pieces: report.steps runs what the report shows (paper.runs, paper.figures, the
controller and road studies), report.numbers computes what its prose quotes, report.sections
writes it section by section into report.document's Doc, which renders Markdown and HTML.
"""

import argparse
import math
import sys
import time
from pathlib import Path

from mrbd import paths
from mrbd_validation import build, road_report
from mrbd_validation.paper import comparison, data, runs
from mrbd_validation.paper import control_comparison as cc
from mrbd_validation.paper import scenarios as ps
from mrbd_validation.report import long_drive_section, sections, steps
from mrbd_validation.report import numbers as num

DEFAULT_OUT = (paths.checkout() or Path.cwd()) / "validation" / "out"


def parse_args(argv=None):
    p = argparse.ArgumentParser(description="Write the paper-vs-FMU validation report.")
    p.add_argument("--fmu", type=Path, default=runs.DEFAULT_FMU, help="the .fmu file")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"output folder (default {DEFAULT_OUT})")
    p.add_argument("--stop-time", type=float, default=20.0, help="simulated time, s (default 20)")
    p.add_argument("--output-interval", type=float, default=1e-3, help="output interval, s (default 1e-3)")
    p.add_argument(
        "--long-drive",
        type=float,
        default=1200.0,
        help="simulated time of each long drive of the section 'Long drives', s (default 1200)",
    )
    p.add_argument(
        "--no-linear-tool",
        action="store_true",
        help="do not build/use mrbd-linear (transmissibility from the Python reference)",
    )
    args = p.parse_args(argv)
    if not (args.stop_time > 0 and math.isfinite(args.stop_time)):
        p.error("--stop-time must be positive")
    if not (args.long_drive > 0 and math.isfinite(args.long_drive)):
        p.error("--long-drive must be positive")
    if not 0 < args.output_interval <= args.stop_time / 8:
        p.error("--output-interval must be > 0 and at most stop-time/8")
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    fmu = args.fmu.resolve()
    if not fmu.is_file():
        print(f"error: FMU not found: {fmu}\nBuild it with: {ps.BUILD_COMMAND}", file=sys.stderr)
        return 2
    import fmpy

    out_dir = args.out.resolve()
    out_dir.mkdir(parents=True, exist_ok=True)
    md = fmpy.read_model_description(str(fmu))
    md_info = {"guid": md.guid, "date": md.generationDateAndTime}
    t_start = time.perf_counter()
    prog = steps.Progress(total=2 + 7 * len(data.UNIT_READINGS) + 6)
    R = {"table3": prog.run("Table 3: MRE element loops", runs.table3)}
    exe = None
    if args.no_linear_tool:
        prog.run("mrbd-linear: skipped (--no-linear-tool)", lambda: None)
    else:
        exe = prog.run(
            "build mrbd-linear (cargo build --release -p mrbd-fmu --bin mrbd-linear)",
            build.build_linear_tool,
            lambda m: print(f"  warning: {m}", flush=True),
        )
    for rd in data.UNIT_READINGS:
        R[rd] = steps.run_reading(prog, rd, fmu, exe, args, R["table3"], out_dir)
    R["control"] = prog.run(
        "semi-active controller vs passive currents (FMU; reference at 20 km/h)",
        cc.compare_and_plot,
        fmu,
        R["optimized"]["sim"]["runs"],
        out_dir,
        args.stop_time,
        args.output_interval,
    )
    R["roads"] = prog.run(
        "ISO 8608 road and bump, bolted and MRE 0/1/2 A (FMU)",
        road_report.run,
        fmu,
        out_dir,
        args.stop_time,
        args.output_interval,
    )
    R["long_drive"] = prog.run(
        "long drives: 1200 s, sine and ISO C, bolted, MRE 0/1/2 A, both adaptation laws (FMU)",
        long_drive_section.run,
        fmu,
        args.long_drive,
    )
    R["comparison"] = prog.run("comparison table", comparison.comparison_rows, R)
    n = num.compute(
        R,
        commit=steps.git_commit(),
        fmu_name=fmu.name,
        md_info=md_info,
        stop_time=args.stop_time,
        output_interval=args.output_interval,
        linear_tool=exe is not None,
    )
    doc = prog.run("compose the report", sections.build_document, R, n, out_dir, prog.times)
    md_path = out_dir / "report.md"
    html_path = out_dir / "validation.html"

    def write():
        md_path.write_text(doc.markdown(), encoding="utf-8")
        html_path.write_text(doc.html("MRBDHalfCar: validation against the paper", out_dir), encoding="utf-8")

    prog.run("write report.md and validation.html", write)
    print(f"report:      {md_path}")
    print(f"html:        {html_path}")
    print(f"total wall time {time.perf_counter() - t_start:.1f} s")
    return 0
