#!/usr/bin/env bash
# The benchmark suite in one command: builds the FMU, runs the criterion
# benches (C ABI cost, ODE floor), the scaling bench, the allocation test,
# the Python peers (scipy, a pythonfmu FMU, fmpy; issue 7) and the sweep-case
# cost (the FMU, the fmpy case, the compiled case, 1 vs 2 Dask workers;
# issue 15), the cost of an FMI call and fmpy's Model Exchange run (issue 18),
# then prints one table.
# Results and logs go to target/bench/ (criterion's to target/bench/criterion);
# the table is also in target/bench/table.txt. Not run by CI.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
start=$(date +%s)
out="$root/target/bench"
export MRBD_BENCH_OUT="$out" CRITERION_HOME="$out/criterion"
# A fresh directory per run: the table must not pick up an earlier run's results.
rm -rf "$out"
mkdir -p "$out/logs"
cat /proc/loadavg > "$out/loadavg_start"

step() { echo "== $1 (log: target/bench/logs/$2.log)" >&2; }
# Runs a logged step; on failure shows the log's end and stops.
logged() {
    local name="$1"; shift
    if ! "$@" > "$out/logs/$name.log" 2>&1; then
        tail -30 "$out/logs/$name.log" >&2
        echo "run_benchmarks: $name failed" >&2
        exit 1
    fi
}

step "venv and the peers' packages" venv
logged venv bash -c "bash validation/ensure_venv.sh && .venv/bin/python -m pip install --quiet --disable-pip-version-check \
    -r validation/benchmark/requirements.txt -r packaging/requirements-build.txt"
step "packaging the FMU (linux64)" build_fmu
logged build_fmu bash validation/build_fmu.sh --platforms linux64
step "criterion: C ABI cost by configuration, step and tolerance" c_abi
logged c_abi cargo bench -p mrbd-bench --bench c_abi
step "criterion: ODE floor" ode_floor
logged ode_floor cargo bench -p mrbd-bench --bench ode_floor
step "criterion: the cost of an FMI call (CS steps and reads, ME calls, instantiate)" fmi_calls
logged fmi_calls cargo bench -p mrbd-bench --bench fmi_calls
step "criterion: FMI 3.0's hot calls beside their FMI 2.0 twins" two_standards
logged two_standards cargo bench -p mrbd-bench --bench two_standards
step "roads: CPU, RHS and steps per simulated s by profile and speed" road_cost
logged road_cost cargo bench -p mrbd-bench --bench road_cost
step "1000 instances on all cores" scaling
logged scaling cargo bench -p mrbd-bench --bench scaling
step "allocation test" allocations
# A failing allocation test is a result (shown as MISSED), not a reason to stop.
cargo test -p mrbd-fmu --test allocations > "$out/logs/allocations.log" 2>&1 \
    || echo "   the allocation test failed; see the table and the log" >&2
step "peers: scipy, pythonfmu, fmpy" peers
logged peers .venv/bin/python -m mrbd_validation.bench.peers --out "$out"
step "sweep case: the FMU's CPU, the fmpy case, the compiled case; isolation_map on 1 and 2 workers" case_cost
logged case_cost .venv/bin/python -m mrbd_validation.bench.case_cost --out "$out"
step "fmpy's CVode run of the paper scenario: the FMU's part and fmpy's" me_share
logged me_share .venv/bin/python -m mrbd_validation.bench.model_exchange_share --out "$out" --criterion "$CRITERION_HOME"
step "the semi-active car over a 1200 s drive: CPU per simulated second per 100 s window" long_drive
logged long_drive .venv/bin/python -m mrbd_validation.bench.long_drive_cost --out "$out"
step "the explorer page: 20 s at 1 ms simulated in headless Chromium" explorer_page
logged explorer_page .venv/bin/python -m mrbd_validation.bench.explorer_page_cost --out "$out"

.venv/bin/python -m mrbd_validation.bench.table --out "$out" --criterion "$CRITERION_HOME" --elapsed $(( $(date +%s) - start ))
