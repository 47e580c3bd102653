"""Prints the one comparison table of issue 7 from what the benchmark run
left behind: criterion's medians (CRITERION_HOME), the JSON files of the
benches, of the allocation test and of peers.py (OUT). Marks each target of
the issue met or missed; the table is also written to OUT/table.txt.
Usage: python -m mrbd_validation.bench.table [--out DIR] [--criterion DIR] [--elapsed SECONDS]
"""

import argparse
import json
import os
from pathlib import Path

from mrbd import paths

# The targets of issue 7; "stretch" values are reported, not required.
A_1MS_MAX_S = 10e-3
A_1MS_STRETCH_S = 5e-3
A_1MS_MAX_ERROR = 1e-6
A_10MS_MAX_S = 3e-3
A_OVER_B_MAX = 1.5
VS_SCIPY_MIN = 500.0
VS_PYTHONFMU_MIN = 50.0
MAX_INSTANCE_BYTES = 16 * 1024
SCALING_MIN = 1.8
# Issue 15: a sweep case against the FMU's own CPU, and the example study on 2 workers.
CASE_VS_FMU_MAX = 1.5
SWEEP_SCALING_MIN = 1.8
# Issue 18: the cost of an FMI call.
ALL_OUTPUTS_VS_ONE_CALL_MAX = 1.2
POSITIONS_VS_ONE_CALL_MAX = 1.1
ONE_POSITION_MAX_NS = 20.0
ME_PAIR_VS_RHS_MAX = 1.3
INSTANTIATE_FREE_MAX_NS = 20e3
# FMI 3.0's hot calls against their FMI 2.0 twins in the same run (--bench two_standards).
FMI3_VS_FMI2_MAX = 1.15


def criterion_medians(home):
    """{(group, function, value): median} from criterion's `new` estimates (ns of CPU time)."""
    medians = {}
    for bench in Path(home).glob("**/new/benchmark.json"):
        b = json.loads(bench.read_text())
        estimates = json.loads((bench.parent / "estimates.json").read_text())
        medians[(b["group_id"], b["function_id"], b["value_str"])] = estimates["median"]["point_estimate"]
    return medians


def load(path):
    return json.loads(path.read_text()) if path.exists() else None


def ms(seconds):
    return "n/a" if seconds is None else f"{seconds * 1e3:.2f} ms"


def status(ok):
    return "n/a" if ok is None else ("met" if ok else "MISSED")


def ratio(x, y):
    return None if x is None or y is None or y == 0 else x / y


def times(r):
    return "" if r is None else f"{r:.3g}×"


class Table:
    def __init__(self):
        self.rows = []

    def add(self, part, what, value, versus="", target="", ok=None):
        self.rows.append((part, what, value, versus, target, status(ok) if target else ""))

    def render(self):
        header = ("part", "what", "value", "ratio", "target", "status")
        widths = [max(len(str(r[i])) for r in self.rows + [header]) for i in range(len(header))]
        line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip()  # noqa: E731
        rule = "-" * len(line(header))
        out, last = [line(header), rule], None
        for r in self.rows:
            if last is not None and r[0] != last:
                out.append("")
            out.append(line(r))
            last = r[0]
        return "\n".join(out)


def c_abi_part(t, crit, c_abi, errors_default):
    """(a): CPU per 20 s by configuration and step; returns the reference configuration's times."""
    found = {}
    for (group, label, step), ns in sorted(crit.items()):
        if group == "c_abi_20s":
            found.setdefault(label, {})[step] = ns * 1e-9
    for label, by_step in found.items():
        for step in ("0.1 ms", "1 ms", "10 ms"):
            cpu = by_step.get(step)
            what = f"{label}, {step} steps: CPU per 20 s"
            if step == "1 ms":
                err = errors_default.get("battery.a") if label == c_abi["reference_configuration"] else None
                ok = None if cpu is None else cpu <= A_1MS_MAX_S and (err is None or err <= A_1MS_MAX_ERROR)
                note = f"battery.a error {err:.1e}" if err is not None else ""
                t.add("(a)", what, ms(cpu), note, f"≤ {ms(A_1MS_MAX_S)}, error ≤ {A_1MS_MAX_ERROR:g}", ok)
                t.add(
                    "(a)",
                    f"{label}, 1 ms steps: stretch",
                    ms(cpu),
                    "",
                    f"≤ {ms(A_1MS_STRETCH_S)}",
                    None if cpu is None else cpu <= A_1MS_STRETCH_S,
                )
            elif step == "10 ms":
                t.add(
                    "(a)",
                    what,
                    ms(cpu),
                    "",
                    f"≤ {ms(A_10MS_MAX_S)}",
                    None if cpu is None else cpu <= A_10MS_MAX_S,
                )
            else:
                t.add("(a)", what, ms(cpu))
    for s in c_abi["skipped"]:
        t.add("(a)", f"{s['label']}: skipped", s["reason"])
    return found


def floor_part(t, crit, floor, c_abi_times):
    stats = {(r["label"], r["tolerance"]): r for r in floor["runs"]}
    tol = floor["default_tolerance"]
    for label in dict.fromkeys(r["label"] for r in floor["runs"]):
        ns = crit.get(("rhs", label, "derivative"))
        run = stats[(label, tol)]
        t.add("(b)", f"{label}: one RHS evaluation (derivative)", "n/a" if ns is None else f"{ns:.1f} ns CPU")
        t.add(
            "(b)",
            f"{label}: RHS per simulated s, tol {tol:g}, one call",
            f"{run['rhs_per_s_one_call']:.0f}",
            f"{run['rhs_per_s_1ms'] / run['rhs_per_s_one_call']:.2f}× at 1 ms steps "
            f"({run['rhs_per_s_1ms']:.0f})",
        )
        floor_s = None if ns is None else ns * 1e-9 * run["rhs_per_s_one_call"] * 20.0
        t.add("(b)", f"{label}: floor = RHS cost × RHS per 20 s", ms(floor_s))
        one_call = crit.get(("simulation_20s", label, "one call"))
        one_call = None if one_call is None else one_call * 1e-9
        t.add(
            "(b)",
            f"{label}: rlib Simulation, 20 s in one call",
            ms(one_call),
            times(ratio(one_call, floor_s)) + " floor",
        )
        a = c_abi_times.get(label, {}).get("1 ms")
        r = ratio(a, floor_s)
        t.add(
            "(b)",
            f"{label}: (a) at 1 ms / floor",
            times(r),
            "",
            f"≤ {A_OVER_B_MAX}×",
            None if r is None else r <= A_OVER_B_MAX,
        )


def accuracy_part(t, crit, peers, c_abi):
    label = c_abi["reference_configuration"]
    for row in peers["sweep"]:
        e = row["errors"]
        cpu = crit.get(("tolerance_1ms", label, f"{row['tolerance']:.0e}".replace("e-0", "e-")))
        t.add(
            "(c)",
            f"solver.tolerance {row['tolerance']:.0e}: error battery.a / battery.z",
            f"{e['battery.a']:.2e} / {e['battery.z']:.2e}",
            f"{ms(None if cpu is None else cpu * 1e-9)} CPU at 1 ms",
        )


def peers_part(t, peers, a_1ms):
    ours = peers["ours"]
    tim = ours["timings"]
    t.add(
        "(d)",
        f"our FMU, C ABI in-process (a), tol {ours['tolerance']:g}",
        ms(a_1ms) + " CPU",
        f"errors {ours['errors']['battery.a']:.1e} / {ours['errors']['battery.z']:.1e}",
    )
    t.add(
        "(d)",
        "our FMU under fmpy: in fmi2DoStep",
        ms(tim["in_fmu_cpu_s"]) + " CPU",
        f"{ms(tim['in_fmu_wall_s'])} wall",
    )
    t.add(
        "(d)",
        "our FMU under fmpy: end-to-end",
        ms(tim["end_to_end_cpu_s"]) + " CPU",
        f"{ms(tim['end_to_end_wall_s'])} wall",
    )
    sp = peers["scipy"]
    r = ratio(sp["timings"]["cpu_s"], a_1ms)
    matched = "" if sp["matched"] else " (accuracy NOT reached)"
    t.add(
        "(d)",
        f"scipy solve_ivp DOP853, rtol {sp['rtol']:.1e}{matched}",
        ms(sp["timings"]["cpu_s"]) + " CPU",
        times(r) + " (a)",
        f"≥ {VS_SCIPY_MIN:g}×",
        None if r is None else r >= VS_SCIPY_MIN and sp["matched"],
    )
    pf = peers["pythonfmu"]
    if "skipped" in pf:
        t.add("(d)", "pythonfmu FMU under fmpy: skipped", pf["skipped"], "", f"≥ {VS_PYTHONFMU_MIN:g}×", None)
        return
    pt = pf["timings"]
    r = ratio(pt["in_fmu_cpu_s"], tim["in_fmu_cpu_s"])
    matched = "" if pf["matched"] else " (accuracy NOT reached)"
    t.add(
        "(d)",
        f"pythonfmu FMU, rtol {pf['rtol']:.1e}{matched}: in fmi2DoStep",
        ms(pt["in_fmu_cpu_s"]) + " CPU",
        f"{times(r)} ours under fmpy; {ms(pt['in_fmu_wall_s'])} wall "
        f"({times(ratio(pt['in_fmu_wall_s'], tim['in_fmu_wall_s']))})",
        f"≥ {VS_PYTHONFMU_MIN:g}×",
        None if r is None else r >= VS_PYTHONFMU_MIN and pf["matched"],
    )
    t.add(
        "(d)",
        "pythonfmu FMU under fmpy: end-to-end",
        ms(pt["end_to_end_cpu_s"]) + " CPU",
        times(ratio(pt["end_to_end_cpu_s"], tim["end_to_end_cpu_s"]))
        + f" ours; {ms(pt['end_to_end_wall_s'])} wall",
    )


def allocations_part(t, out):
    inst = load(out / "allocations_instance.json")
    if inst is None:
        t.add("(e)", "allocation test", "n/a (no results)")
    else:
        b = inst["bytes_initialised"]
        t.add(
            "(e)",
            "heap bytes per initialised instance",
            f"{b} B",
            f"{inst['bytes_after_20s']} B after 20 s",
            f"< {MAX_INSTANCE_BYTES} B",
            b < MAX_INSTANCE_BYTES and inst["bytes_after_20s"] < MAX_INSTANCE_BYTES,
        )
    for path in sorted(out.glob("allocations_steps_*.json")):
        s = json.loads(path.read_text())
        where = ", ".join(f"{n} at t = {tt:g} s" for tt, n in s["allocating_steps"][:3])
        t.add(
            "(e)",
            f"{s['label']}, {s['step_s'] * 1e3:g} ms: allocations per DoStep+GetReal",
            f"{s['per_step']:.1e}",
            f"{s['allocations']} in {s['steps']} steps" + (f" ({where})" if where else ""),
            "0",
            s["allocations"] == 0,
        )
    me = load(out / "allocations_model_exchange.json")
    if me is not None:
        t.add(
            "(e)",
            f"Model Exchange: allocations in {me['rhs']} RHS calls (RK4 host), outputs and {me['events']} "
            "event",
            f"{me['allocations']}",
            "",
            "0",
            me["allocations"] == 0,
        )


def scaling_part(t, scaling):
    single = scaling["single"]
    for key, what in (
        ("single", "1 instance, 1 thread"),
        ("many_one_thread", f"{scaling['instances']} instances, 1 thread"),
        (
            "many_all_cores",
            f"{scaling['instances']} instances, {scaling['many_all_cores']['threads']} threads",
        ),
    ):
        s = scaling[key]
        r = ratio(s["per_wall_s"], single["per_wall_s"])
        last = key == "many_all_cores"
        # CPU s per wall s: how many cores the run actually got on a shared machine.
        cores_got = s["per_wall_s"] / s["per_cpu_s"]
        t.add(
            "(f)",
            f"{what}: simulated s per CPU s / per wall s",
            f"{s['per_cpu_s']:.0f} / {s['per_wall_s']:.0f}",
            f"{times(r)} single (wall), {times(ratio(s['per_cpu_s'], single['per_cpu_s']))} (CPU); got "
            f"{cores_got:.2f} cores",
            f"≥ {SCALING_MIN}× on {scaling['cores']} cores" if last else "",
            (r >= SCALING_MIN) if last else None,
        )


def case_cost_part(t, cc):
    """(g): one mrbd-sweep case (isolation_map's settings) and the study on Dask."""
    costs = cc["costs"]
    fmu, old, new = (
        costs["compiled"]["fmu_cpu_s"],
        costs["fmpy"]["case_cpu_s"],
        costs["compiled"]["case_cpu_s"],
    )
    where = ", ".join(
        f"{k} {v:g}" if isinstance(v, (int, float)) else f"{k} {v}" for k, v in cc["case"].items()
    )
    t.add(
        "(g)",
        f"sweep case ({where}), 20 s at 1 ms, 7 outputs: the FMU's CPU",
        ms(fmu),
        "fmi2DoStep + fmi2GetReal from compiled code",
    )
    t.add(
        "(g)", "sweep case before: fmpy.simulate_fmu (runner fmpy)", ms(old), times(ratio(old, fmu)) + " FMU"
    )
    r = ratio(new, fmu)
    t.add(
        "(g)",
        "sweep case now: compiled loop (runner compiled)",
        ms(new),
        times(r)
        + f" FMU, {times(ratio(old, new))} faster; metrics "
        + ("identical" if cc["metrics_equal"] else "DIFFER"),
        f"≤ {CASE_VS_FMU_MAX:g}× FMU",
        None if r is None else r <= CASE_VS_FMU_MAX and cc["metrics_equal"],
    )
    sc = cc.get("scaling")
    if sc:
        one, two = sc["1"], sc["2"]
        r = cc["scaling_ratio"]

        # Busy: the cases' CPU over wall time x threads, i.e. how much of a core each
        # worker thread got; well below 1 means the machine was busy with others.
        def busy(run, n):
            return f"workers busy {100 * run['cases_per_s'] * run['case_cpu_ms'] / 1e3 / n:.0f} %"

        t.add(
            "(g)",
            f"isolation_map ({one['cases']} cases), 1 worker: cases per s",
            f"{one['cases_per_s']:.1f}",
            f"{one['case_cpu_ms']:.1f} ms CPU per case, FMU {100 * one['fmu_share_of_cases']:.0f} % of it; "
            + busy(one, 1),
        )
        t.add(
            "(g)",
            "isolation_map, 2 workers: cases per s",
            f"{two['cases_per_s']:.1f}",
            times(r) + f" 1 worker; {busy(two, 2)}; load {cc['load_average_start'][0]:.2f} at start",
            f"≥ {SWEEP_SCALING_MIN}×",
            r >= SWEEP_SCALING_MIN,
        )


def road_part(t, road, cc):
    """(r): each road's cost (benchmarks/benches/road_cost.rs) and the ISO study's case."""
    target = road["target_vs_sine"]
    for r in road["runs"]:
        iso_c = r["road"] == "ISO C"
        t.add(
            "(r)",
            f"{r['road']} {r['speed_kmh']:g} km/h, 20 s in one call: CPU",
            ms(r["cpu_s"]),
            f"{times(r['vs_sine'])} sine; {r['rhs_per_s']:.0f} RHS/s, {r['steps_per_s']:.0f} steps/s, "
            f"{r['ns_per_rhs']:.0f} ns/RHS (road alone {r['road_ns_per_evaluation']:.0f}); "
            f"instantiation {r['new_us']:.1f} µs",
            f"≤ {target:g}× sine" if iso_c else "",
            r["vs_sine"] <= target if iso_c else None,
        )
    iso = (cc or {}).get("iso_case")
    if iso:
        r = iso["compiled_over_fmu"]
        t.add(
            "(r)",
            "iso_road_monte_carlo case (10 s, ISO C 60 km/h, MRE 2 A): cases per s serially",
            f"{iso['cases_per_s']:.1f}",
            f"case {ms(iso['case_cpu_s'])} = {times(r)} FMU's {ms(iso['fmu_cpu_s'])}; isolation_map's "
            f"{1.0 / cc['costs']['compiled']['case_cpu_s']:.1f}",
            f"≤ {CASE_VS_FMU_MAX:g}× FMU",
            r <= CASE_VS_FMU_MAX,
        )


def rhs_ratio(r):
    return "" if r is None else times(r) + " RHS"


def fmi_calls_part(t, crit, label, share):
    """(h): the cost of an FMI call (--bench fmi_calls), against one right-hand side (--bench ode_floor)."""
    run = lambda what: crit.get(("co_simulation_20s", what, "20 s"))  # noqa: E731
    me = lambda what: crit.get(("model_exchange", what, "per call"))  # noqa: E731
    points = 20000
    steps, one, positions, every = (
        run("1 ms steps"),
        run("1 ms steps+one position"),
        run("1 ms steps+positions"),
        run("1 ms steps+all outputs"),
    )
    one_call = run("one call")
    rhs = crit.get(("rhs", label, "derivative"))
    if steps is None or one_call is None:
        t.add("(h)", "fmi_calls", "n/a (no results)")
        return
    ns = lambda x: "n/a" if x is None else f"{x:.0f} ns"  # noqa: E731
    # Per communication point: the difference of two 20 s runs over their 20 000 points.
    diff = lambda a, b: None if a is None or b is None else (a - b) / points  # noqa: E731
    t.add("(h)", f"{label}: one RHS evaluation through the rlib", ns(rhs))
    t.add("(h)", "20 s in one fmi2DoStep", ms(one_call * 1e-9), f"{ms(steps * 1e-9)} in 1 ms steps")
    overhead = diff(steps, one_call)
    t.add(
        "(h)",
        "overhead per communication point (20 s at 1 ms - in one call) / 20 000",
        ns(overhead),
        rhs_ratio(ratio(overhead, rhs)),
    )
    for what, total, target in (
        ("all outputs", every, ALL_OUTPUTS_VS_ONE_CALL_MAX),
        ("the six positions", positions, POSITIONS_VS_ONE_CALL_MAX),
    ):
        r = ratio(total, one_call)
        t.add(
            "(h)",
            f"20 s at 1 ms, {what} read after each step / in one call",
            times(r),
            "",
            f"≤ {target:g}×",
            None if r is None else r <= target,
        )
    get_all, get_one = diff(every, steps), diff(one, steps)
    r = ratio(get_all, rhs)
    t.add(
        "(h)",
        "fmi2GetReal of all outputs after a step",
        ns(get_all),
        rhs_ratio(r),
        "< 1 RHS",
        None if r is None else r < 1.0,
    )
    t.add(
        "(h)",
        "fmi2GetReal of one position after a step",
        ns(get_one),
        "",
        f"< {ONE_POSITION_MAX_NS:g} ns",
        None if get_one is None else get_one < ONE_POSITION_MAX_NS,
    )
    iteration, set_states, at_state = (
        me("set states+derivatives"),
        me("set states"),
        me("set states+all outputs"),
    )
    pair = me("states+derivatives")
    outputs = None if set_states is None or at_state is None else at_state - set_states
    r = ratio(pair, rhs)
    t.add(
        "(h)",
        "ME: fmi2SetContinuousStates + fmi2GetDerivatives",
        ns(pair),
        rhs_ratio(r),
        f"≤ {ME_PAIR_VS_RHS_MAX:g}× RHS",
        None if r is None else r <= ME_PAIR_VS_RHS_MAX,
    )
    t.add(
        "(h)",
        "ME: the same with fmi2SetTime (a host solver's right-hand side)",
        ns(iteration),
        rhs_ratio(ratio(iteration, rhs)),
    )
    t.add("(h)", "ME: fmi2GetReal of all outputs at a new state", ns(outputs), rhs_ratio(ratio(outputs, rhs)))
    if share and share.get("fmu_cpu_s") is not None:
        fmu, fmpy = share["fmu_cpu_s"], share["fmpy_cpu_s"]
        calls = share["calls"].get("fmi2GetDerivatives", 0)
        t.add(
            "(h)",
            f"fmpy CVode, {share['stop_time']:g} s paper scenario: inside the FMU / in fmpy",
            f"{ms(fmu)} / {ms(fmpy)}",
            f"{100 * fmu / share['run_cpu_s']:.1f} % in the FMU; {calls} RHS (counted × cost)",
            "FMU < fmpy",
            fmu < fmpy,
        )
    life = crit.get(("lifecycle", "instantiate+free", "Co-Simulation"))
    t.add(
        "(h)",
        "fmi2Instantiate + fmi2FreeInstance",
        ns(life),
        "",
        f"≤ {INSTANTIATE_FREE_MAX_NS * 1e-3:g} µs",
        None if life is None else life <= INSTANTIATE_FREE_MAX_NS,
    )


def two_standards_part(t, crit, out):
    """(i): FMI 3.0's hot calls against their FMI 2.0 twins, measured side by side (--bench two_standards)."""
    cs = lambda what, s: crit.get(("two_standards_cs", what, s))  # noqa: E731
    me = lambda what, s: crit.get(("two_standards_me", what, s))  # noqa: E731
    sub = lambda a, b, n=1: None if a is None or b is None else (a - b) / n  # noqa: E731
    ns = lambda x: "n/a" if x is None else f"{x:.0f} ns"  # noqa: E731
    life = lambda s: crit.get(("two_standards_lifecycle", "instantiate+free", s))  # noqa: E731
    rows = {}
    for s in ("FMI 2.0", "FMI 3.0"):
        steps, call = cs("1 ms steps", s), cs("one call", s)
        every, one = cs("1 ms steps+all outputs", s), cs("1 ms steps+one position", s)
        at_state, set_states = me("set states+all outputs", s), me("set states", s)
        rows[s] = [
            ("20 s at 1 ms, nothing read / in one call", ratio(steps, call), times),
            ("20 s at 1 ms, one position read / in one call", ratio(one, call), times),
            ("20 s at 1 ms, every output read / in one call", ratio(every, call), times, True),
            ("overhead per communication point", sub(steps, call, 20000)),
            ("getter of every output after a step", sub(every, steps, 20000), ns, True),
            ("getter of one position after a step", sub(one, steps, 20000)),
            ("ME: SetContinuousStates + derivatives", me("states+derivatives", s), ns, True),
            ("ME: SetTime + the pair", me("set states+derivatives", s), ns, True),
            ("ME: getter of every output at a new state", sub(at_state, set_states)),
            ("instantiate + free (Co-Simulation)", life(s)),
        ]
    # (what, value[, format, targeted]): nanoseconds and no target unless said.
    rows = {s: [r + (ns, False)[len(r) - 2 :] for r in v] for s, v in rows.items()}
    if all(v is None for _, v, _, _ in rows["FMI 3.0"]):
        t.add("(i)", "two_standards", "n/a (no results)")
        return
    for (what, v2, fmt, targeted), (_, v3, _, _) in zip(rows["FMI 2.0"], rows["FMI 3.0"]):
        r = ratio(v3, v2)
        t.add(
            "(i)",
            f"{what}: FMI 3.0 / FMI 2.0",
            f"{fmt(v3)} / {fmt(v2)}",
            times(r),
            f"≤ {FMI3_VS_FMI2_MAX:g}×" if targeted else "",
            None if r is None else r <= FMI3_VS_FMI2_MAX,
        )
    alloc = load(out / "allocations_fmi3.json")
    if alloc is not None:
        t.add(
            "(i)",
            f"FMI 3.0: allocations in {alloc['steps']} CS steps and {alloc['rhs']} ME right-hand sides "
            "(Set/GetFloat64 each)",
            f"{alloc['co_simulation']} + {alloc['model_exchange']}",
            "",
            "0",
            alloc["co_simulation"] == 0 and alloc["model_exchange"] == 0,
        )


def long_drive_part(t, r):
    """(j) the CPU per simulated second of the semi-active car, per 100 s window (bench.long_drive_cost)."""
    for name, per_window in r["cpu_per_simulated_s"].items():
        t.add(
            "(j)",
            f"{r['stop_time']:g} s drive, {name}: CPU per simulated s, "
            f"first / last / max {r['window']:g} s window",
            f"{ms(per_window[0])} / {ms(per_window[-1])} / {ms(max(per_window))}",
            f"max/min {r['spread'][name]:.2f}",
            f"max/min ≤ {r['spread_max']:g}" if name == "leakage" else "",
            r["spread"][name] <= r["spread_max"] if name == "leakage" else None,
        )


def explorer_page_part(t, r):
    """(k) 20 s at 1 ms output in the explorer page, headless Chromium (bench.explorer_page_cost)."""
    for name, best in r["best"].items():
        t.add(
            "(k)",
            f"explorer page, 20 s at 1 ms: {name}",
            ms(best),
            f"best of {len(r['seconds'][name])}",
            f"≤ {ms(r['target_s'])}",
            best <= r["target_s"],
        )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=paths.target_dir() / "bench")
    parser.add_argument(
        "--criterion",
        type=Path,
        default=Path(os.environ.get("CRITERION_HOME", paths.target_dir() / "criterion")),
    )
    parser.add_argument("--elapsed", type=float, default=None)
    args = parser.parse_args()
    out = args.out
    crit = criterion_medians(args.criterion)
    c_abi = load(out / "c_abi.json")
    peers = load(out / "peers.json")
    floor = load(out / "floor.json")
    scaling = load(out / "scaling.json")
    case_cost = load(out / "case_cost.json")
    me_share = load(out / "model_exchange_share.json")
    long_drive = load(out / "long_drive_cost.json")
    explorer_page = load(out / "explorer_page_cost.json")
    errors_default = peers["ours"]["errors"] if peers else {}

    t = Table()
    c_abi_times = c_abi_part(t, crit, c_abi, errors_default)
    a_1ms = c_abi_times.get(c_abi["reference_configuration"], {}).get("1 ms")
    floor_part(t, crit, floor, c_abi_times)
    if peers:
        accuracy_part(t, crit, peers, c_abi)
        peers_part(t, peers, a_1ms)
    allocations_part(t, out)
    if scaling:
        scaling_part(t, scaling)
    if case_cost:
        case_cost_part(t, case_cost)
    fmi_calls_part(t, crit, c_abi["reference_configuration"], me_share)
    two_standards_part(t, crit, out)
    if load(out / "road.json"):
        road_part(t, load(out / "road.json"), case_cost)
    if long_drive:
        long_drive_part(t, long_drive)
    if explorer_page:
        explorer_page_part(t, explorer_page)

    start_load = (
        (out / "loadavg_start").read_text().split()[:3] if (out / "loadavg_start").exists() else ["?"]
    )
    end_load = Path("/proc/loadavg").read_text().split()[:3]
    scenario = peers["scenario"] if peers else {}
    lines = [
        "MRBDHalfCar benchmark: 20 s simulated, 20 km/h sine road; "
        f"{os.cpu_count()} cores, load average {' '.join(start_load)} at start, {' '.join(end_load)} at end"
        + (f", {args.elapsed:.0f} s in all" if args.elapsed else ""),
        f"FMU {c_abi['fmu']}, {c_abi['outputs']} Real outputs read after every step; default "
        "solver.tolerance "
        f"{floor['default_tolerance']:g}",
        "(a)-(c) medians of criterion samples of the benchmarking thread's CPU time; (d), (f) medians of "
        f"{scenario.get('repeats', 3)} runs (one instance in (f): 21); errors are max |x - x_ref| / peak "
        "|x_ref| against the Python reference at "
        f"rtol {scenario.get('reference_rtol', 0):g}; peers matched to our FMU's errors at its default "
        "tolerance",
        "(g) medians of the running thread's CPU time over 9 (compiled) / 3 (fmpy) runs of one sweep case; "
        "cases per s from first submission to last result (wall clock: needs the cores free)",
        "",
        t.render(),
    ]
    text = "\n".join(lines)
    print(text)
    (out / "table.txt").write_text(text + "\n")


if __name__ == "__main__":
    main()
