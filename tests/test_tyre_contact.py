"""The tyre that can leave the road (docs/model.md "Tyres"): tyre.contact = unilateral floors the
total tyre force at zero. Over a large bump at speed both wheels hop, briefly:

- Co-Simulation (the FMU's integrator, which steps to each contact change) against the independent
  reference (mrbd.reference, which restarts scipy at each root of a contact indicator);
- Model Exchange under fmpy's CVode, whose event indicators are the contact indicators, against the
  accurate Co-Simulation;
- without lift-off (the paper's scenarios) unilateral gives linear's results bit for bit.

The reference's energy audit with the unilateral tyre is in tests/test_reference_model.py.
"""

import os
import shutil

import numpy as np
import pytest

from importers.fmi_sim import FMI_SIM, run_fmi_sim_columns
from mrbd import reference, road
from mrbd.stepper import CosimStepper

BUMP, UNILATERAL, LINEAR = 3, 2, 1
KMH_80 = 80 / 3.6
#: A 0.2 m half-sine bump, 0.5 m long, 2 m ahead, at 80 km/h: each wheel leaves the road once
#: for a few tens of milliseconds, and the run costs a fraction of a second.
HOP = {
    "speed": KMH_80,
    "road.profile": BUMP,
    "road.bump.height": 0.2,
    "road.bump.length": 0.5,
    "road.bump.position": 2.0,
    "tyre.contact": UNILATERAL,
}
HOP_ROAD = road.Bump(0.2, 0.5, 2.0)
STOP = 1.0
INDICATORS = ("tyre.front.contactIndicator", "tyre.rear.contactIndicator")
COMPARED = (
    "battery.a",
    "battery.z",
    "chassis.z",
    "wheel.front.z",
    "wheel.rear.z",
    "mount.front.force",
    *INDICATORS,
)
PAPER = [
    (kmh, mount, current)
    for kmh in (10, 20, 30)
    for mount, current in (("bolted", 2.0), ("mre", 1.0), ("mre", 2.0))
]


@pytest.fixture(scope="module")
def stepper(unzipdir, model_description):
    return CosimStepper(unzipdir, model_description)


def lift_offs(g):
    """How often a contact indicator falls through zero (a wheel leaves the road)."""
    return int(np.sum((g[:-1] > 0.0) & (g[1:] <= 0.0)))


def test_co_simulation_matches_the_reference_over_the_hop(stepper):
    run = stepper.simulate(
        {**HOP, "solver.tolerance": 1e-10}, stop_time=STOP, output_interval=1e-3, outputs=COMPARED
    )
    ref = reference.simulate(run["time"], speed=KMH_80, road=HOP_ROAD, tyre_contact="unilateral")
    # Both wheels hop once each: the run is the case it claims to be.
    assert [lift_offs(ref[n]) for n in INDICATORS] == [1, 1]
    assert [lift_offs(run[n]) for n in INDICATORS] == [1, 1]
    worst = {}
    for name in COMPARED:
        peak = np.max(np.abs(ref[name]))
        worst[name] = np.max(np.abs(run[name] - ref[name])) / peak
    print({k: f"{v:.1e}" for k, v in worst.items()})
    # Measured: at most 8.6e-11 of the peak (battery.a; 5e-12 to 9e-11 over the others); the
    # limit asked is 1e-6.
    assert max(worst.values()) < 1e-9, worst
    # The linear tyre pulls the wheels back where the unilateral one lets them fly.
    linear = reference.simulate(run["time"], speed=KMH_80, road=HOP_ROAD)
    assert np.max(np.abs(linear["wheel.front.z"] - ref["wheel.front.z"])) > 1e-3  # measured: 8.6 mm


@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
def test_model_exchange_locates_the_contact_changes_as_state_events(fmu_path, standard):
    """fmpy's CVode with the two event indicators (FMI 2.0 numberOfEventIndicators, FMI 3.0
    <EventIndicator>) against the accurate FMI 2.0 Co-Simulation. fmpy records
    each state event as two rows at its time (before and after): those are the contact changes,
    left out of the comparison on the 1 ms grid."""
    from fmpy import simulate_fmu

    from mrbd_validation.model_exchange_agreement import CS_TOLERANCE, ME_RTOL, disagreement, outputs_of

    names = outputs_of(fmu_path)
    common = dict(stop_time=STOP, output_interval=1e-3, output=names + list(INDICATORS))
    cs = simulate_fmu(
        str(fmu_path),
        fmi_type="CoSimulation",
        start_values={**HOP, "solver.tolerance": CS_TOLERANCE},
        **common,
    )
    me_path = fmu_path if standard == "fmi2" else fmu_path.parent / "fmi3" / fmu_path.name
    me = simulate_fmu(
        str(me_path),
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=ME_RTOL,
        start_values=HOP,
        **common,
    )
    on_grid = np.abs(me["time"] * 1e3 - np.round(me["time"] * 1e3)) < 1e-6
    # The bump's ends under each tyre are time events; the rest of the extra rows are state events.
    wheelbase = reference.VEHICLE_DEFAULTS["l_f"] + reference.VEHICLE_DEFAULTS["l_r"]
    road_events = np.array([x + lag for x in HOP_ROAD.breakpoints for lag in (0.0, wheelbase)]) / KMH_80
    off_grid = me[~on_grid]
    crossing = off_grid[np.min(np.abs(off_grid["time"][:, None] - road_events[None, :]), axis=1) > 1e-9]
    events = np.unique(crossing["time"])
    # The four contact changes (each wheel off and on again), where the indicators are zero.
    assert events.size == 4, events
    rows = me[on_grid]
    rows = rows[np.r_[rows["time"][1:] != rows["time"][:-1], True]]  # after a time event on the grid
    assert np.allclose(rows["time"], cs["time"], rtol=0, atol=1e-9)
    assert np.all(np.min(np.abs([crossing[n] for n in INDICATORS]), axis=0) < 1e-3)  # N, of 1e4
    worst, output = disagreement(cs, rows, names + list(INDICATORS))
    print(f"ME vs CS: {worst:.2e} of the peak ({output}); state events at {events}")
    # Measured: 7.4e-9 of the peak (mount.power), FMI 2.0 and 3.0 alike; the limit asked is 1e-6.
    assert worst < 1e-7, f"{output} {worst:.2e}"


def paper_runs(stepper, cases, stop):
    names = ["battery.a", "battery.z", "mount.front.force", "wheel.front.z", *INDICATORS]
    for kmh, mount, current in cases:
        values = {"speed": kmh / 3.6, "mount": 1 if mount == "bolted" else 2, "current": current}
        linear, unilateral = (
            stepper.simulate(
                {**values, "tyre.contact": c}, stop_time=stop, output_interval=1e-3, outputs=names
            )
            for c in (LINEAR, UNILATERAL)
        )
        # The tyres stay on the road throughout, with a margin.
        for g in INDICATORS:
            assert np.min(linear[g]) > 0.1 * linear[g][0], (kmh, mount, g)
        assert [n for n in names if linear[n].tobytes() != unilateral[n].tobytes()] == [], (kmh, mount)


def test_without_lift_off_unilateral_is_linear_bit_for_bit(stepper):
    """Three of the paper's nine scenarios over 5 s (all nine over 20 s behind MRBD_SLOW_TESTS=1)."""
    paper_runs(stepper, [PAPER[0], PAPER[4], PAPER[8]], 5.0)


@pytest.mark.skip_allowed_in_ci("one of the exhaustive checks, behind MRBD_SLOW_TESTS=1")
@pytest.mark.skipif(not os.environ.get("MRBD_SLOW_TESTS"), reason="slow: set MRBD_SLOW_TESTS=1")
def test_the_nine_paper_scenarios_are_the_same_with_unilateral_tyres(stepper):
    paper_runs(stepper, PAPER, 20.0)


def test_the_static_loads_are_the_documented_ones(stepper):
    run = stepper.simulate(
        {"tyre.contact": UNILATERAL, "speed": 0.0},  # standing: the road does not move the tyres
        stop_time=0.0,
        output_interval=1e-3,
        outputs=["tyre.front.staticLoad", "tyre.rear.staticLoad", *INDICATORS],
    )
    mine = reference.static_tyre_loads()
    assert [run["tyre.front.staticLoad"][0], run["tyre.rear.staticLoad"][0]] == pytest.approx(mine, rel=1e-14)
    # At rest the indicators are the static loads; docs/model.md gives 4 426.5 N and 6 458.9 N.
    assert [run[n][0] for n in INDICATORS] == [
        run["tyre.front.staticLoad"][0],
        run["tyre.rear.staticLoad"][0],
    ]
    assert mine == pytest.approx((4426.5, 6458.9), abs=0.05)


def crossings(t, g):
    """The times at which g changes sign, linearly interpolated."""
    i = np.nonzero(np.sign(g[:-1]) != np.sign(g[1:]))[0]
    return t[i] - g[i] * (t[i + 1] - t[i]) / (g[i + 1] - g[i])


@pytest.mark.skip_allowed_in_ci("fmi-sim is not installed by the test command (about 11 min of CPU to build)")
def test_fmi_sim_stops_at_the_contact_changes_in_model_exchange(fmu_path, tmp_path):
    """fmi-sim's Model Exchange (explicit Euler at the experiment's 1 ms) over the hop: it sees the
    contact indicators change sign and handles each as a state event (a repeated row at the event),
    touch-downs included, where no time or step event falls, and counts the two lift-offs."""
    if shutil.which(FMI_SIM) is None:
        pytest.skip(f"{FMI_SIM} is not installed: tests/importers/install.sh --with-fmi-sim")
    stop = 0.4
    header, rows, log, _ = run_fmi_sim_columns(
        fmu_path, tmp_path, "model-exchange", start_values=HOP, stop_time=stop
    )
    assert "ERROR" not in log, log[-2000:]
    col = {name: rows[:, j] for j, name in enumerate(header)}
    assert col["validity.tyreLiftOff"][-1] == 2
    t_ref = np.linspace(0.0, stop, 40001)
    ref = reference.simulate(t_ref, speed=KMH_80, road=HOP_ROAD, tyre_contact="unilateral")
    changes = np.sort(np.concatenate([crossings(t_ref, ref[name]) for name in INDICATORS]))
    assert len(changes) == 4, changes  # each wheel off and on once
    t = col["time"]
    events = t[1:][np.diff(t) == 0.0]
    # Measured: 0.76 and 0.09 ms after the lift-offs (the validity monitor's step event in the same
    # step; the state event follows a step later), 2.65 and 2.71 ms after the touch-downs, where only
    # the state event falls (Euler's drift at 1 ms). 10 ms, not 10x: the bump's and the monitors' other
    # events lie within 27 ms of some change.
    late = [events[events >= tc].min(initial=np.inf) - tc for tc in changes]
    assert max(late) < 0.01, (changes, events)
