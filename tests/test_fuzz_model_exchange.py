"""Seeded fuzzing of what a host's solver sends a Model Exchange FMU at every
right-hand side: fmi2SetContinuousStates, fmi2SetTime and fmi2GetDerivatives
with random finite and non-finite vectors, random lengths and magnitudes from
denormals to 1e308, on each of the four FMUs.

Every call must end in one of the outcomes the standard allows, predicted
here from the arguments alone:

- fmi2OK, or for fmi2GetDerivatives fmi2Discard ("perform a smaller step size
  and evaluate the model equations again", FMI 2.0, 2.1.3) with finite
  derivatives whenever it says OK;
- fmi2Error for an array whose length is not nx ("provided for checking
  purposes"), a NULL array, a non-finite state or time, a time before the
  start time; with one message "<function>: <reason>".

Never a crash. After fmi2Discard the instance stays in continuous-time mode and
the next call works as usual; after fmi2Error it is in the error state, and the
standard's way back, fmi2SetFMUstate to a state saved before, must work. At the
end the instance must still compute the right-hand side of a fresh instance
bit for bit.
"""

import math
import random
import sys
from collections import Counter
from pathlib import Path

import pytest
from fmpy import extract, read_model_description

from mrbd.fmi_logging import MESSAGES
from support.fmi2_abi import DISCARD, ERROR, OK, WARNING, doubles, load_library
from support.model_exchange import MEInst, model_of, valid_states

FMUS = ("MRBDHalfCar", "MRBDPack", "HalfCarBody", "MRBDFullCar", "MRBDPack4", "FullCarBody")
CALLS_PER_FMU = 3000  # 0.6-0.8 s CPU per FMU on this 2-core machine (measured)
SEED = 20261217
MAX_DOUBLE = sys.float_info.max
DENORMAL = 5e-324
START = 0.0


@pytest.fixture(scope="module", params=FMUS)
def fmu(request, fmu_path, tmp_path_factory):
    """(library, model description, Model) of one packaged FMU."""
    path = Path(fmu_path).with_name(f"{request.param}.fmu")
    md = read_model_description(str(path))
    unzipped = extract(str(path), unzipdir=str(tmp_path_factory.mktemp(request.param)))
    lib = load_library(Path(unzipped) / "binaries" / "linux64" / f"{md.modelExchange.modelIdentifier}.so")
    return lib, md.guid, model_of(md)


# ------------------------------------------------------------ the generator


class Fuzzer:
    def __init__(self, rng, model):
        self.rng = rng
        self.m = model

    def length(self):
        """nx most of the time, else a wrong one (0, off by one, random, huge)."""
        nx = self.m.nx
        if self.rng.random() < 0.7:
            return nx
        return self.rng.choice(
            [0, nx - 1, nx + 1, self.rng.randrange(0, 4 * nx), 1 << self.rng.randrange(20, 62)]
        )

    def finite(self, nominal, scale):
        r = self.rng.random()
        if r < 0.05:
            return self.rng.choice(
                [DENORMAL, -DENORMAL, DENORMAL * self.rng.randrange(1, 1 << 20), 0.0, -0.0]
            )
        if r < 0.08:
            return self.rng.choice([MAX_DOUBLE, -MAX_DOUBLE, 1e300, -1e300])
        return self.rng.gauss(0.0, 1.0) * nominal * scale

    def states(self, n):
        """The buffer for a call announcing n values: n values (at most nx + 1;
        a longer announced length must be refused before anything is read).
        A state near its nominal scale or far beyond it (up to 1e200 nominals);
        in a third of the vectors one to three NaN or infinities."""
        nominals = self.m.nominals + (1.0,)
        scale = 10.0 ** self.rng.choice([0, 0, 0, 1, 3, 6, 50, 200])
        x = [self.finite(nominals[k], scale) for k in range(min(n, self.m.nx + 1))]
        if x and self.rng.random() < 0.33:
            for _ in range(self.rng.randrange(1, 4)):
                x[self.rng.randrange(len(x))] = self.rng.choice([math.nan, math.inf, -math.inf])
        return x

    def time(self):
        r = self.rng.random()
        if r < 0.06:
            return math.nan
        if r < 0.12:
            return self.rng.choice([math.inf, -math.inf])
        if r < 0.2:
            return START - 10.0 ** self.rng.uniform(-6, 3)  # clearly before the start
        if r < 0.25:
            return self.rng.choice([1e300, MAX_DOUBLE, DENORMAL, -0.0, START])
        return START + self.rng.uniform(0.0, 20.0)


# ----------------------------------------------------------- the oracle


def expected_set_states(model, n, x):
    if n != model.nx:
        return (
            ERROR,
            f"fmi2SetContinuousStates: x has {n} elements, but {model.identifier} has {model.nx} continuous "
            "states",
        )
    bad = [k for k, v in enumerate(x[:n]) if not math.isfinite(v)]
    if bad:
        k = bad[0]
        return ERROR, f"fmi2SetContinuousStates: x[{k}] ({model.states[k]}) = "
    return OK, None


def expected_set_time(t):
    if not math.isfinite(t):
        return ERROR, "fmi2SetTime: time = "
    if t < START:
        return ERROR, f"s is before the start time {START:g} s"
    return OK, None


def expected_get_derivatives(model, n, null):
    # The count is checked before the pointer: an array of the wrong length is never formed.
    if n != model.nx:
        return (
            ERROR,
            f"fmi2GetDerivatives: derivatives has {n} elements, but {model.identifier} has {model.nx} "
            "continuous states",
        )
    if null:
        return ERROR, f"fmi2GetDerivatives: derivatives is NULL but {n} values were announced"
    return None, None  # OK or DISCARD, depending on the state


def one_message(i, function, status, start):
    """The call logged exactly one message, '<function>: ...', at its status."""
    logged = [m for m in MESSAGES[start:] if m[0] == i.name]
    assert len(logged) == 1, logged
    (name, logged_status, category, text) = logged[0]
    assert text.startswith(function + ": "), text
    if status == ERROR:
        assert (logged_status, category) == (ERROR, "logStatusError"), logged[0]
    else:  # Discard is logged as a warning (no discard category is declared)
        assert logged_status in (WARNING, DISCARD) and category == "logStatusWarning", logged[0]
    return text


# --------------------------------------------------------------- the run


def started(lib, guid, model):
    i = MEInst(lib, guid, model, "fuzz")
    assert i.setup(START) == OK and i.enter() == OK and i.exit() == OK
    status, _ = i.new_discrete_states()
    assert status == OK and i.enter_continuous_time_mode() == OK
    assert i.set_time(0.1) == OK and i.set_states(valid_states(model)) == OK
    return i


def fuzz(lib, guid, model, calls, seed):
    """Runs `calls` random calls; returns the outcome counts."""
    rng = random.Random(seed)
    gen = Fuzzer(rng, model)
    i = started(lib, guid, model)
    status, saved = i.get_state()
    assert status == OK
    counts = Counter()
    try:
        for _ in range(calls):
            op = rng.choice(("fmi2SetContinuousStates", "fmi2SetTime", "fmi2GetDerivatives"))
            start = len(MESSAGES)
            if op == "fmi2SetContinuousStates":
                n = gen.length()
                x = gen.states(n)
                status = lib.fmi2SetContinuousStates(i.c, doubles(*x), n)
                want, message = expected_set_states(model, n, x)
            elif op == "fmi2SetTime":
                t = gen.time()
                status = lib.fmi2SetTime(i.c, t)
                want, message = expected_set_time(t)
            else:
                n, null = gen.length(), rng.random() < 0.05
                out = None if null else doubles(*([0.0] * (model.nx + 1)))
                status = lib.fmi2GetDerivatives(i.c, out, n)
                want, message = expected_get_derivatives(model, n, null)
                if want is None:
                    assert status in (OK, DISCARD), status
                    want = status
                    if status == OK:
                        assert all(math.isfinite(out[k]) for k in range(n)), list(out)
                    else:
                        message = "fmi2GetDerivatives: the derivative of "
            assert status == want, (op, status, want, [m[3] for m in MESSAGES[start:]])
            counts[(op, {OK: "OK", DISCARD: "Discard", ERROR: "Error"}[status])] += 1
            if status == OK:
                assert [m for m in MESSAGES[start:] if m[0] == i.name and m[1] >= WARNING] == []
                continue
            text = one_message(i, op, status, start)
            assert message in text, (message, text)
            if status == ERROR:
                # The error state; the standard's way back is a state saved before.
                assert lib.fmi2SetFMUstate(i.c, saved) == OK
    finally:
        assert i.free_state(saved) == OK
    # Still the same model: the right-hand side at a known (t, x) is a fresh instance's, bit for bit.
    fresh = started(lib, guid, model)
    for inst in (i, fresh):
        assert inst.set_time(0.25) == OK and inst.set_states(valid_states(model)) == OK
    assert i.get_derivatives() == fresh.get_derivatives()
    assert i.get_derivatives()[0] == OK
    fresh.free()
    i.free()
    return counts


def test_fuzz_states_time_and_derivatives(fmu):
    lib, guid, model = fmu
    counts = fuzz(lib, guid, model, CALLS_PER_FMU, SEED + model.nx)
    assert sum(counts.values()) == CALLS_PER_FMU
    # Every outcome class was exercised. Measured (3000 calls each): MRBDHalfCar SetContinuousStates
    # OK 499 / Error 546, SetTime OK 845 / Error 172, GetDerivatives OK 521 / Discard 116 / Error 301;
    # MRBDPack 462 / 527, 796 / 203, 561 / 98 / 353; HalfCarBody (linear: only states near 1e300
    # overflow) 449 / 542, 823 / 226, 625 / 17 / 318; MRBDFullCar 441 / 534, 820 / 200, 541 / 133 / 331;
    # MRBDPack4 468 / 532, 816 / 184, 571 / 111 / 318; FullCarBody (linear) 445 / 522, 798 / 215,
    # 655 / 31 / 334.
    for key in [
        ("fmi2SetContinuousStates", "OK"),
        ("fmi2SetContinuousStates", "Error"),
        ("fmi2SetTime", "OK"),
        ("fmi2SetTime", "Error"),
        ("fmi2GetDerivatives", "OK"),
        ("fmi2GetDerivatives", "Discard"),
        ("fmi2GetDerivatives", "Error"),
    ]:
        assert counts[key] >= 10, dict(counts)
    print(f"\n{model.identifier}: {dict(sorted(counts.items()))}")
