"""The internal road profiles of the packaged FMU (docs/road.md): the ISO 8608
random road's measured PSD against its class line, the road the FMU applies
against mrbd.road (written from the documentation), the whole car against
the independent reference on an ISO road and over a bump, and the misuse of
every road parameter.

The runs go through mrbd.stepper (the FMU's own fmi2DoStep in a compiled
loop), so the long PSD runs cost the FMU's time only."""

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from mrbd import reference, road
from mrbd.stepper import CosimStepper

KMH_60, KMH_20 = 60 / 3.6, 20 / 3.6
ISO, BUMP = 2, 3
ROAD_OUTPUTS = ("road.front.height", "road.rear.height", "road.front.heightRate", "road.rear.heightRate")


@pytest.fixture(scope="module")
def stepper(unzipdir, model_description):
    return CosimStepper(unzipdir, model_description)


def wheelbase():
    v = reference.VEHICLE_DEFAULTS
    return v["l_f"] + v["l_r"]


# --- the ISO 8608 road's spectrum ---

DX = 0.1  # m between samples: Nyquist 5 cycles/m, above the band's 2.83
DISTANCE = 4000.0  # m of road per run
SEGMENT = 2000.0  # m per Welch segment (resolution 5e-4 cycles/m), Hann, half overlap


def third_octave_levels(z, gd0):
    """The level in dB of each third octave of the band: Welch's PSD of the
    heights z (one every DX metres) averaged over it (mrbd.road.third_octave_psd)
    against the class line averaged over it."""
    _, measured, expected = road.third_octave_psd(z, DX, SEGMENT, gd0)
    return 10.0 * np.log10(measured / expected)


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("iso_class", ["A", "C", "E"])
def test_the_iso_road_psd_is_the_class_line_within_1_5_db(stepper, iso_class, seed):
    # Bolted at a loose tolerance: the road outputs are the profile at each
    # communication point whatever the integrator does (checked to 1e-13 below).
    values = {
        "speed": KMH_60,
        "road.profile": ISO,
        "road.iso.class": "ABCDEFGH".index(iso_class) + 1,
        "road.iso.seed": seed,
        "mount": 1,
        "solver.tolerance": 1e-4,
    }
    run = stepper.simulate(
        values, stop_time=DISTANCE / KMH_60, output_interval=DX / KMH_60, outputs=["road.front.height"]
    )
    levels = third_octave_levels(run["road.front.height"], road.iso_class_gd0(iso_class))
    assert levels.size == 24
    # Measured: within 0.72 dB in every third octave for every class and
    # seed (the worst one the lowest, where a segment holds few periods); the
    # issue's limit.
    assert np.max(np.abs(levels)) < 1.5, np.round(levels, 2)


def test_the_psd_check_sees_a_road_of_the_wrong_class():
    """The check above fails for a road one class off (6 dB) and for lines of
    amplitude sqrt(P) instead of sqrt(2 P) (3 dB)."""
    x = np.arange(0.0, DISTANCE, DX)
    realisation = road.Iso8608(road.iso_class_gd0("C"), seed=1)
    z = realisation.height(x, 1)[0]
    assert np.max(np.abs(third_octave_levels(z, road.iso_class_gd0("C")))) < 1.5
    assert np.min(third_octave_levels(z, road.iso_class_gd0("B"))) > 4.5
    assert np.max(third_octave_levels(z / math.sqrt(2.0), road.iso_class_gd0("C"))) < -1.5


# --- the road the FMU applies ---


def test_the_fmu_applies_the_documented_roads_and_the_rear_one_l_over_v_later(stepper):
    cases = [
        (
            {"speed": KMH_60, "road.profile": ISO, "road.iso.class": 3, "road.iso.seed": 11},
            road.Iso8608(road.iso_class_gd0("C"), seed=11),
        ),
        (
            {
                "speed": KMH_60,
                "road.profile": ISO,
                "road.iso.class": 9,
                "road.iso.Gd0": 1e-3,
                "road.iso.waviness": 2.5,
                "road.iso.nMin": 0.05,
                "road.iso.nMax": 4.0,
                "road.iso.seed": 2,
            },
            road.Iso8608(1e-3, waviness=2.5, n_min=0.05, n_max=4.0, seed=2),
        ),
        (
            {
                "speed": KMH_20,
                "road.profile": BUMP,
                "road.bump.height": 0.1,
                "road.bump.length": 0.5,
                "road.bump.position": 2.0025,
            },
            road.Bump(0.1, 0.5, 2.0025),
        ),
        (
            {
                "speed": KMH_20,
                "road.profile": BUMP,
                "road.bump.height": -0.05,
                "road.bump.length": 0.8,
                "road.bump.position": 1.0025,
                "road.bump.shape": 2,
            },
            road.Bump(-0.05, 0.8, 1.0025, "cosine"),
        ),
    ]
    for values, profile in cases:
        run = stepper.simulate(values, stop_time=2.0, output_interval=1e-3, outputs=ROAD_OUTPUTS)
        v, t = values["speed"], run["time"]
        for tyre, lag in (("front", 0.0), ("rear", wheelbase())):
            x = v * t - lag
            # The piece each tyre is on, by distance (the bumps start and end between the 1 ms points).
            pieces = np.searchsorted(np.asarray(profile.breakpoints), x, side="right")
            z, slope = np.zeros_like(x), np.zeros_like(x)
            for piece in np.unique(pieces):
                at = pieces == piece
                z[at], slope[at] = profile.height(x[at], piece)
            height, rate = run[f"road.{tyre}.height"], run[f"road.{tyre}.heightRate"]
            # Measured: 4.7e-14 m and 1.1e-11 m/s at most (the ISO road's 193
            # cosines summed in another order); 10x and more.
            assert np.max(np.abs(height - z)) < 1e-12, (values, tyre)
            assert np.max(np.abs(rate - v * slope)) < 1e-10, (values, tyre)
            assert np.ptp(height) > 0.02, "the road is really there"
        # The rear tyre gets the front's road L/v later: L/v is a whole number
        # of 1 ms points at 20 and 60 km/h (405 and 135).
        shift = round(wheelbase() / v / 1e-3)
        assert abs(shift * 1e-3 - wheelbase() / v) < 1e-12
        for quantity, limit in (("height", 1e-12), ("heightRate", 1e-10)):
            front, rear = run[f"road.front.{quantity}"], run[f"road.rear.{quantity}"]
            assert np.max(np.abs(front[:-shift] - rear[shift:])) < limit, (values, quantity)
            assert np.all(rear[:shift] == 0.0), "the rear tyre is on the flat approach before L/v"


def test_the_same_seed_is_the_same_road_bit_for_bit(stepper):
    values = {"speed": KMH_60, "road.profile": ISO, "road.iso.seed": 123}
    a, b, c = (
        stepper.simulate(dict(values, **extra), stop_time=1.0, output_interval=1e-3, outputs=ROAD_OUTPUTS)
        for extra in ({}, {}, {"road.iso.seed": 124})
    )
    for name in ROAD_OUTPUTS:
        assert a[name].tobytes() == b[name].tobytes(), name
    assert np.max(np.abs(a["road.front.height"] - c["road.front.height"])) > 1e-3


# --- the car against the independent reference ---


@pytest.mark.parametrize("case", ["iso-C-60kmh-mre-1A", "bump-20kmh-mre-2A", "pothole-cosine-20kmh-bolted"])
def test_the_fmu_matches_the_independent_reference(stepper, case):
    values, profile, stop = {
        "iso-C-60kmh-mre-1A": (
            {
                "speed": KMH_60,
                "road.profile": ISO,
                "road.iso.class": 3,
                "road.iso.seed": 1,
                "mount": 2,
                "current": 1.0,
            },
            road.Iso8608(road.iso_class_gd0("C"), seed=1),
            2.0,
        ),
        "bump-20kmh-mre-2A": (
            {"speed": KMH_20, "road.profile": BUMP, "road.bump.height": 0.1, "mount": 2, "current": 2.0},
            road.Bump(0.1, 0.5, 5.0),
            3.0,
        ),
        "pothole-cosine-20kmh-bolted": (
            {
                "speed": KMH_20,
                "road.profile": BUMP,
                "road.bump.height": -0.05,
                "road.bump.shape": 2,
                "mount": 1,
            },
            road.Bump(-0.05, 0.5, 5.0, "cosine"),
            3.0,
        ),
    }[case]
    compared = ["battery.a", "battery.z", "mount.front.force"]
    run = stepper.simulate(values, stop_time=stop, output_interval=1e-3, outputs=compared)
    ref = reference.simulate(
        run["time"],
        speed=values["speed"],
        mount="bolted" if values["mount"] == 1 else "mre",
        current=values.get("current", 2.0),
        road=profile,
    )
    for name in compared:
        peak = np.max(np.abs(ref[name]))
        # Measured for battery.a: 3.2e-9 (ISO), 1.2e-8 (bump), 1.0e-8
        # (pothole) of the peak; the limit is 1e-6.
        assert np.max(np.abs(run[name] - ref[name])) < 1e-6 * peak, (name, peak)
    assert np.max(np.abs(ref["battery.a"])) > 1.0, "a run with something in it"


# --- misuse ---

BAD_ROAD = [
    ({"road.profile": 4}, "fmi2SetInteger", "road.profile = 4 is not one of 1 (sine), 2 (iso8608), 3 (bump)"),
    ({"road.iso.class": 10}, "fmi2SetInteger", "road.iso.class = 10 is not one of 1 (A),"),
    ({"road.iso.class": 0}, "fmi2SetInteger", "road.iso.class = 0 is not one of 1 (A),"),
    ({"road.iso.seed": -1}, "fmi2SetInteger", "road.iso.seed = -1 is outside its range [0, 2147483647]"),
    ({"road.iso.Gd0": -1e-6}, "fmi2SetReal", "road.iso.Gd0 = -0.000001 m3 is outside its range [0, ..] m3"),
    ({"road.iso.Gd0": math.nan}, "fmi2SetReal", "road.iso.Gd0 = NaN is not a finite number"),
    ({"road.iso.waviness": math.inf}, "fmi2SetReal", "road.iso.waviness = inf is not a finite number"),
    ({"road.iso.nMin": math.nan}, "fmi2SetReal", "road.iso.nMin = NaN is not a finite number"),
    ({"road.iso.nMax": 0.0}, "fmi2SetReal", "road.iso.nMax = 0 1/m is outside its range [0.0001, 100] 1/m"),
    (
        {"road.profile": ISO, "road.iso.nMin": 3.0},
        "fmi2ExitInitializationMode",
        "road.iso.nMin = 3 1/m and road.iso.nMax = 2.83 1/m: the band needs 0 < nMin < nMax",
    ),
    (
        {"road.bump.length": -0.5},
        "fmi2SetReal",
        "road.bump.length = -0.5 m is outside its range [0.001, ..] m",
    ),
    ({"road.bump.position": -1.0}, "fmi2SetReal", "road.bump.position = -1 m is outside its range [0, ..] m"),
    ({"road.bump.height": math.nan}, "fmi2SetReal", "road.bump.height = NaN is not a finite number"),
    ({"road.bump.height": 2.0}, "fmi2SetReal", "road.bump.height = 2 m is outside its range [-1, 1] m"),
    ({"road.bump.shape": 3}, "fmi2SetInteger", "road.bump.shape = 3 is not one of 1 (halfSine), 2 (cosine)"),
]


@pytest.mark.parametrize(
    "values,function,message",
    BAD_ROAD,
    ids=[
        m.split(" = ")[0] + ("-" + str(next(iter(v.values()))) if len(v) == 1 else "-band")
        for v, _, m in BAD_ROAD
    ],
)
def test_bad_road_parameters_fail_with_a_clear_message(make_instance, values, function, message):
    d = make_instance(f"bad-road-{message.split(' = ')[0]}-{len(values)}")
    with pytest.raises(FMICallException, match=rf"{function} failed with status 3 \(error\)"):
        d.initialize(values)
    assert any(m.startswith(f"{function}: {message}") for m in d.messages()), d.messages()
    # Refused, nothing else breaks: a fresh instance runs on the ISO road.
    ok = make_instance("good-road")
    ok.initialize({"road.profile": ISO})
    ok.step(1e-2)


# --- the sweep's studies over the roads ---


def test_the_road_studies_sweep_class_and_seed(model_description):
    from mrbd import paths
    from mrbd.sweep import study as study_mod

    root = paths.checkout()
    iso = study_mod.load(root / "validation" / "studies" / "iso_road_monte_carlo.toml").cases(
        model_description
    )
    assert len(iso) == 2 * 12 * 4
    seen = {(c.start_values["road.iso.class"], c.start_values["road.iso.seed"]) for c in iso}
    assert seen == {(k, s) for k in (3, 4) for s in range(1, 13)}
    assert all(c.start_values["road.profile"] == ISO and math.isnan(c.derived["f_road_hz"]) for c in iso)
    bump = study_mod.load(root / "validation" / "studies" / "bump_shock.toml").cases(model_description)
    assert len(bump) == 24 and all(c.start_values["road.profile"] == BUMP for c in bump)
    assert {"peak_a", "peak_deflection"} <= set(
        study_mod.load(root / "validation" / "studies" / "bump_shock.toml").metrics
    )


# --- the same roads in FMI 3.0 and in Model Exchange ---

ROAD_RUNS = {
    "iso-C-60kmh-mre-2A": (
        {"speed": KMH_60, "road.profile": ISO, "road.iso.seed": 5, "mount": 2, "current": 2.0},
        3.0,
    ),
    "bump-20kmh-mre-1A": ({"speed": KMH_20, "road.profile": BUMP, "mount": 2, "current": 1.0}, 3.0),
}


@pytest.mark.parametrize("case", ROAD_RUNS)
def test_fmi3_co_simulation_drives_the_same_roads_bit_for_bit(fmu_path, case):
    from fmpy import simulate_fmu

    start, stop = ROAD_RUNS[case]
    names = ["battery.a", "mount.front.deflection", *ROAD_OUTPUTS]
    a, b = (
        simulate_fmu(str(path), stop_time=stop, output_interval=1e-3, output=names, start_values=start)
        for path in (fmu_path, fmu_path.parent / "fmi3" / fmu_path.name)
    )
    assert [n for n in names if not np.array_equal(a[n], b[n])] == []


def test_model_exchange_meets_the_bump_ends_as_time_events(fmu_path):
    """fmpy's CVode over the bump: the four kinks are time events, and the
    run agrees with the accurate Co-Simulation as on the sine."""
    from mrbd_validation.model_exchange_agreement import both, disagreement

    start, stop = ROAD_RUNS["bump-20kmh-mre-1A"]
    cs, me, names = both(fmu_path, stop, start)
    worst, output = disagreement(cs, me, names)
    # Measured: 2.8e-8 (mount.front.deflectionRate; peak battery.a 46.5 m/s2); the
    # limit of the sine runs in test_model_exchange.py.
    assert worst < 1e-6, f"{output} {worst:.2e}"


def test_half_car_body_has_the_same_roads(fmu_path, tmp_path):
    from fmpy import extract, read_model_description

    body = fmu_path.parent / "HalfCarBody.fmu"
    stepper = CosimStepper(extract(str(body), unzipdir=str(tmp_path)), read_model_description(str(body)))
    run = stepper.simulate(
        {"speed": KMH_60, "road.profile": ISO, "road.iso.class": 5, "road.iso.seed": 9},
        stop_time=1.0,
        output_interval=1e-3,
        outputs=["road.front.height", "road.rear.heightRate"],
    )
    profile = road.Iso8608(road.iso_class_gd0("E"), seed=9)
    x = KMH_60 * run["time"]
    assert np.max(np.abs(run["road.front.height"] - profile.height(x, 1)[0])) < 1e-12
    on = x >= wheelbase()
    assert (
        np.max(np.abs(run["road.rear.heightRate"][on] - KMH_60 * profile.height(x[on] - wheelbase(), 1)[1]))
        < 1e-10
    )
