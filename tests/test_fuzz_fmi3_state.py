"""Seeded fuzzing of fmi3DeserializeFMUState, Model Exchange and
Co-Simulation: every truncation of a valid blob, bit flips, flips with the
checksum recomputed (so that the parser's own checks, not the checksum, must
catch them), random bytes, and blobs of another model, format version or
interface. The standard asks (FMI 3.0, 2.2.6.4) that a serialised state can be
read back into an instance of the same FMU; everything else must end in
fmi3Error with one message "fmi3DeserializeFMUState: cannot read the state:
...", no state handed out, and no crash. A valid round trip is bit-identical:
the bytes serialise again to the same bytes, and an instance restored from
them continues exactly like the one they came from.

The test command flips one seeded bit in every byte; MRBD_SLOW_TESTS=1 flips
every bit and runs more random blobs."""

import os
import random
import struct

import pytest
from fmpy import extract, read_model_description

import fmi3_ctypes as F
from fmi3_ctypes import CS, ERROR, ME, OK, Inst3, bring_to, doubles

SLOW = os.environ.get("MRBD_SLOW_TESTS") == "1"
MODELS = ("MRBDHalfCar", "MRBDPack", "HalfCarBody", "MRBDFullCar", "MRBDPack4", "FullCarBody")
#: The models whose own blobs are fuzzed (the binary is one; the full car's state is the largest, the
#: four-pad pack and the full car's body have tables of their own).
FUZZED = ("MRBDHalfCar", "MRBDFullCar", "MRBDPack4", "FullCarBody")
#: The models whose intact blob is read back.
READ_BACK = ("MRBDHalfCar", "MRBDFullCar", "MRBDPack4", "FullCarBody")
ROUND_TRIP = READ_BACK
#: The pack's attachment points displaced before it starts (at rest it would give zero outputs): the
#: left-hand ones 2 mm down, the right-hand ones 2 mm up, so that the battery heaves and rolls.
PACK_DISPLACEMENT = {"frontLeft": -0.002, "frontRight": 0.002, "rearLeft": -0.002, "rearRight": 0.002}


@pytest.fixture(scope="module")
def fmi3(fmu_path, tmp_path_factory):
    folder = fmu_path.parent / "fmi3"
    lib = F.load(extract(str(folder / "MRBDHalfCar.fmu"), unzipdir=str(tmp_path_factory.mktemp("fmi3fuzz"))))
    tokens = {m: F.token_of(folder / f"{m}.fmu") for m in MODELS}
    vr = {
        v.name: v.valueReference for v in read_model_description(str(folder / "MRBDPack4.fmu")).modelVariables
    }
    inputs = {"MRBDPack4": [(vr[f"attachment.{c}.z"], z) for c, z in PACK_DISPLACEMENT.items()]}
    return lib, tokens, inputs


@pytest.fixture(scope="module")
def outputs(fmu_path):
    """Each fuzzed model's Float64 outputs (MRBDHalfCar: 23, vr 28-50; MRBDFullCar: 89; MRBDPack4: 37;
    FullCarBody: 41)."""
    return {
        m: [
            v.valueReference
            for v in read_model_description(str(fmu_path.parent / "fmi3" / f"{m}.fmu")).modelVariables
            if v.causality == "output" and v.type == "Float64"
        ]
        for m in FUZZED
    }


def fnv1a_64(data):
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def reseal(data):
    """The blob with its trailing FNV-1a 64 checksum recomputed (layout: fmu-src/src/instance/snapshot.rs)."""
    return data[:-8] + struct.pack("<Q", fnv1a_64(data[:-8]))


def started(lib, token, interface, state=None, inputs=None):
    inst = Inst3(lib, token, interface)
    for vr, value in inputs or []:
        assert lib.fmi3SetFloat64(inst.c, F.uints(vr), 1, doubles(value), 1) == OK
    bring_to(inst, state or ("stepMode" if interface == CS else "continuousTimeMode"))
    return inst


def blob_of(inst):
    return inst.serialize(inst.saved)


def refused(inst, data, what):
    """Deserialising `data` fails with one message and hands out no state; the instance is then restored."""
    start = len(F.MESSAGES3)
    status, s = inst.deserialize(data)
    logged = [m for m in F.MESSAGES3[start:] if m[0] == inst.number]
    assert status == ERROR, (what, status)
    assert s.value is None, what
    assert len(logged) == 1 and logged[0][3].startswith("fmi3DeserializeFMUState: cannot read the state: "), (
        what,
        logged,
    )
    return logged[0][3]


def back_to_work(inst):
    """The standard's way out of an error: fmi3SetFMUState to the state saved before."""
    assert inst.lib.fmi3SetFMUState(inst.c, inst.saved) == OK
    assert_steps(inst)


def run_once(inst):
    """One right-hand side (Model Exchange): its status."""
    n = inst.nx()
    return inst.lib.fmi3GetContinuousStateDerivatives(inst.c, doubles(*[0.0] * n), n)


def assert_steps(inst):
    if inst.interface == CS:
        assert inst.step(0.01) == OK
        inst.time -= 0.01
        assert inst.lib.fmi3SetFMUState(inst.c, inst.saved) == OK
    else:
        n = inst.nx()
        assert inst.lib.fmi3GetContinuousStateDerivatives(inst.c, doubles(*[0.0] * n), n) == OK


@pytest.mark.parametrize("model", ROUND_TRIP)
@pytest.mark.parametrize("interface", [CS, ME])
def test_round_trip_is_bit_identical(fmi3, outputs, interface, model):
    lib, tokens, inputs = fmi3
    OUTPUTS = outputs[model]
    a = started(lib, tokens[model], interface, inputs=inputs.get(model))
    b = Inst3(lib, tokens[model], interface)
    try:
        data = blob_of(a)
        status, s = b.deserialize(data)
        assert status == OK
        assert b.serialize(s) == data, "the restored state serialises to other bytes"
        assert lib.fmi3SetFMUState(b.c, s) == OK and b.free_state(s) == OK
        b.time = a.time
        if interface == CS:
            for _ in range(100):
                assert a.step(0.01) == OK and b.step(0.01) == OK
            assert a.time == b.time
        else:
            a.euler(0.001, 100)
            b.euler(0.001, 100)
        # The same outputs bit for bit after 1 s (CS) or 100 right-hand sides (ME).
        ya, yb = a.get_float64(OUTPUTS), b.get_float64(OUTPUTS)
        assert ya[0] == yb[0] == OK
        assert struct.pack(f"<{len(OUTPUTS)}d", *ya[1]) == struct.pack(f"<{len(OUTPUTS)}d", *yb[1])
        assert any(abs(v) > 1e-6 for v in ya[1]), "outputs that are all zero test nothing"
    finally:
        a.free()
        b.free()


@pytest.mark.parametrize("model", FUZZED)
@pytest.mark.parametrize("interface", [CS, ME])
def test_every_truncation_is_refused(fmi3, interface, model):
    lib, tokens, inputs = fmi3
    inst = started(lib, tokens[model], interface, inputs=inputs.get(model))
    try:
        data = blob_of(inst)
        for n in range(len(data)):
            refused(inst, data[:n], f"{n} of {len(data)} bytes")
        # One byte more is refused too (the declared length is checked).
        refused(inst, data + b"\0", "one byte appended")
        back_to_work(inst)
    finally:
        inst.free()


@pytest.mark.parametrize("model", FUZZED)
@pytest.mark.parametrize("interface", [CS, ME])
def test_bit_flips_are_refused(fmi3, interface, model):
    """Any flipped bit is caught (by the magic, version, length, checksum or the checksum itself)."""
    lib, tokens, inputs = fmi3
    inst = started(lib, tokens[model], interface, inputs=inputs.get(model))
    rng = random.Random(14)
    try:
        data = bytearray(blob_of(inst))
        for at in range(len(data)):
            for bit in range(8) if SLOW else [rng.randrange(8)]:
                flipped = bytearray(data)
                flipped[at] ^= 1 << bit
                refused(inst, bytes(flipped), f"bit {bit} of byte {at}")
        back_to_work(inst)
    finally:
        inst.free()


@pytest.mark.parametrize("model", READ_BACK)
@pytest.mark.parametrize("interface", [CS, ME])
def test_resealed_flips_never_crash(fmi3, interface, model):
    """With the checksum recomputed, a flip reaches the parser: it is refused, or read as a state whose every
    value the parser accepted; fmi3SetFMUState then takes it or refuses it with a message, and the instance
    still works after restoring the state saved before."""
    lib, tokens, inputs = fmi3
    inst = started(lib, tokens[model], interface, inputs=inputs.get(model))
    rng = random.Random(1414)
    outcomes = {"refused": 0, "read": 0, "set": 0}
    try:
        data = bytearray(blob_of(inst))
        positions = range(len(data) - 8) if SLOW else rng.sample(range(len(data) - 8), 300)
        for at in positions:
            flipped = bytearray(data)
            flipped[at] ^= 1 << rng.randrange(8)
            start = len(F.MESSAGES3)
            status, s = inst.deserialize(reseal(bytes(flipped)))
            if status != OK:
                assert status == ERROR and s.value is None
                outcomes["refused"] += 1
            else:
                outcomes["read"] += 1
                status = lib.fmi3SetFMUState(inst.c, s)
                assert status in (OK, ERROR)
                outcomes["set"] += status == OK
                assert inst.free_state(s) == OK
                if status == OK and interface == ME:
                    # The model evaluates the state it was given, or says why it cannot (never
                    # fmi3Fatal). Not in Co-Simulation: restoring checks the declared ranges (a coil
                    # current flipped to 6.8e38 A is refused, test below), but the positions and
                    # velocities declare none, and a step from a flipped one can take seconds.
                    status = run_once(inst)
                    outcomes[f"run {status}"] = outcomes.get(f"run {status}", 0) + 1
                    assert status in (OK, F.WARNING, F.DISCARD, ERROR), status
            assert all(
                m[1] in (OK, F.WARNING, F.DISCARD, ERROR) for m in F.MESSAGES3[start:]
            )  # never fmi3Fatal
            back_to_work(inst)
        # Measured (seed 1414, 300 flips): both outcomes occur; flips in the header are refused, most flips in
        # the values are read (a changed float is still a float).
        print(f"{interface}: {len(data)} bytes, resealed flips: {outcomes}")
        assert outcomes["refused"] >= 10 and outcomes["read"] >= 10, outcomes
    finally:
        inst.free()


@pytest.mark.parametrize("interface", [CS, ME])
def test_a_coil_current_outside_its_declared_range_is_refused(fmi3, interface, model_description):
    """A resealed state whose front coil current is 6.8e38 A (a flip of 2 A's exponent) is refused by
    name: before the range check, a step from it took 11 s (measured)."""
    lib, tokens, inputs = fmi3
    inst = started(lib, tokens["MRBDHalfCar"], interface)
    try:
        data = blob_of(inst)
        (guid_len,) = struct.unpack_from("<I", data, 20)
        # Payload: 5 header words, the parameters, the simulation flag, current, t_start, t, the
        # integrator's time, the horizon, then the 20 states (the front coil at slot 18).
        n_parameters = sum(v.causality == "parameter" for v in model_description.modelVariables)
        at = 24 + guid_len + 8 * (5 + n_parameters + 1 + 5 + 18)
        assert struct.unpack_from("<d", data, at)[0] == 2.0
        crafted = bytearray(data)
        struct.pack_into("<d", crafted, at, 6.8e38)
        message = refused(inst, reseal(bytes(crafted)), "coil current 6.8e38 A")
        assert "control.front.coilCurrent = 6.8e38 A, outside its declared range [0, 2]" in message, message
        back_to_work(inst)
    finally:
        inst.free()


@pytest.mark.parametrize("model", FUZZED)
@pytest.mark.parametrize("interface", [CS, ME])
def test_random_bytes_are_refused(fmi3, interface, model):
    lib, tokens, inputs = fmi3
    inst = started(lib, tokens[model], interface, inputs=inputs.get(model))
    rng = random.Random(3)
    try:
        data = blob_of(inst)
        for k in range(2000 if SLOW else 200):
            n = rng.choice([0, 1, 7, 8, 19, 20, 24, len(data), rng.randrange(4 * len(data))])
            junk = bytes(rng.randrange(256) for _ in range(n))
            if k % 2:
                # The right magic, version and length, so the checksum must catch it.
                junk = (data[:20] + junk[20 : len(data)]).ljust(len(data), b"\0")
            refused(inst, junk, f"random blob {k} of {len(junk)} bytes")
        back_to_work(inst)
    finally:
        inst.free()


@pytest.mark.parametrize(
    "other,model",
    [
        ("MRBDPack", "MRBDHalfCar"),
        ("HalfCarBody", "MRBDHalfCar"),
        ("MRBDFullCar", "MRBDHalfCar"),
        ("MRBDHalfCar", "MRBDFullCar"),
        ("MRBDPack", "MRBDFullCar"),
        ("MRBDPack4", "MRBDFullCar"),
        ("MRBDFullCar", "FullCarBody"),
        ("MRBDPack4", "FullCarBody"),
        ("FullCarBody", "MRBDPack4"),
        ("MRBDPack", "MRBDPack4"),
    ],
)
@pytest.mark.parametrize("interface", [CS, ME])
def test_a_state_of_another_model_is_refused(fmi3, interface, other, model):
    lib, tokens, inputs = fmi3
    source = started(lib, tokens[other], interface, inputs=inputs.get(other))
    inst = started(lib, tokens[model], interface, inputs=inputs.get(model))
    try:
        message = refused(inst, blob_of(source), f"a state of {other}")
        assert "the state belongs to another FMU or build" in message, message
        back_to_work(inst)
    finally:
        source.free()
        inst.free()


@pytest.mark.parametrize("model", FUZZED)
@pytest.mark.parametrize("interface", [CS, ME])
def test_another_format_version_is_refused(fmi3, interface, model):
    lib, tokens, inputs = fmi3
    inst = started(lib, tokens[model], interface, inputs=inputs.get(model))
    try:
        data = blob_of(inst)
        (version,) = struct.unpack_from("<I", data, 8)
        for other in (version - 1, version + 1, 0xFFFFFFFF):
            message = refused(
                inst, reseal(data[:8] + struct.pack("<I", other) + data[12:]), f"version {other}"
            )
            assert f"format version {other} is not supported" in message, message
        back_to_work(inst)
    finally:
        inst.free()


@pytest.mark.parametrize("interface", [CS, ME])
def test_a_state_of_the_other_interface_is_not_set(fmi3, interface):
    """The bytes of the other interface's instance read as a state, which fmi3SetFMUState refuses with a
    message."""
    lib, tokens, inputs = fmi3
    other = started(lib, tokens["MRBDHalfCar"], ME if interface == CS else CS)
    inst = started(lib, tokens["MRBDHalfCar"], interface)
    try:
        status, s = inst.deserialize(blob_of(other))
        assert status == OK
        start = len(F.MESSAGES3)
        assert lib.fmi3SetFMUState(inst.c, s) == ERROR
        logged = [m[3] for m in F.MESSAGES3[start:] if m[0] == inst.number]
        assert len(logged) == 1 and logged[0].startswith("fmi3SetFMUState: "), logged
        assert inst.free_state(s) == OK
        back_to_work(inst)
    finally:
        other.free()
        inst.free()
