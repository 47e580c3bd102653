"""Independent reference model of the half car with MRE battery-pack dampers.

Implements the model described in docs/ (model.md, mre-mount.md, road.md, bolted.md,
linear-analysis.md) with numpy and scipy only, written without looking at the FMU
sources so the two can validate each other.

Everything is SI: m, s, kg, N, rad, A, J, W. Motions are measured from static
equilibrium (gravity is not modelled) and every state starts at zero at t = 0.

Public API:
    TABLE1, PARAMETER_SETS, VEHICLE_DEFAULTS, VEHICLE_KEYS, OUTPUT_KEYS
    mre_params(parameter_set, current), mre_pad_force(delta, delta_dot, params, sinh), math_sinh(x)
    simulate(t_eval, speed, mount, current, parameter_set, n_pad, amplitude,
             wavelength, vehicle, current_schedule, rtol, atol, road, tyre_contact)
    static_tyre_loads(vehicle, mount)
    energy_budget(t_eval, **simulate_kwargs)       (energy audit for the tests)
    linear_matrices(mount, current, parameter_set, n_pad, vehicle)
    frequency_response(f_hz, speed, mount, current, parameter_set, n_pad, vehicle)
    transmissibility(f_hz, speed, ...)
    modal_analysis(mount, current, parameter_set, n_pad, vehicle)
"""

import math
import time as _time
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import eig, eigh
from scipy.optimize import linear_sum_assignment

# --------------------------------------------------------------------------
# Data
# --------------------------------------------------------------------------

#: Table 1 of the paper exactly as printed, in test-rig units
#: (k0 N/mm, c0 N*s/mm, alpha N, beta 1/mm), keyed by current in A.
TABLE1 = {
    "yu2016": {
        1: {"k0": 16.382, "c0": 0.648, "alpha": 3.795, "beta": 1.227},
        2: {"k0": 21.093, "c0": 1.063, "alpha": 31.803, "beta": 0.640},
    },
    "optimized": {
        1: {"k0": 18.02, "c0": 0.713, "alpha": 4.174, "beta": 1.350},
        2: {"k0": 22.096, "c0": 1.063, "alpha": 33.916, "beta": 0.648},
    },
}

# Test-rig (mm) -> SI factors of docs/mre-mount.md.
_MM_TO_SI = {"k0": 1000.0, "c0": 1000.0, "alpha": 1.0, "beta": 1000.0}


def _converted(table, factors):
    return {i: {name: value * factors[name] for name, value in row.items()} for i, row in table.items()}


#: Parameter sets of docs/mre-mount.md, in SI (k0 N/m, c0 N*s/m, alpha N, beta 1/m),
#: keyed by current (1 A, 2 A).
PARAMETER_SETS = {
    "optimized": _converted(TABLE1["optimized"], _MM_TO_SI),
    "yu2016": _converted(TABLE1["yu2016"], _MM_TO_SI),
    # The printed numbers read directly as SI; only for the paper's figures.
    "paper_units": _converted(TABLE1["optimized"], dict.fromkeys(_MM_TO_SI, 1.0)),
}

I_MAX = 2.0  # A, top of the valid current range [0, I_MAX]

_TABLE2 = {
    "m_s": 850.0,
    "m_u1": 30.0,
    "m_u2": 30.0,
    "m_b": 200.0,  # kg
    "r_f": 0.887,
    "r_r": 1.392,
    "l_f": 1.13,
    "l_r": 1.12,  # m
    "r_1": 0.265,
    "r_2": 0.265,  # m
    "k_s1": 16000.0,
    "k_s2": 16000.0,  # N/m
    "c_s1": 2500.0,
    "c_s2": 1500.0,  # N*s/m
    "k_t1": 90000.0,
    "k_t2": 160000.0,  # N/m
    "c_t1": 180.0,
    "c_t2": 130.0,  # N*s/m
}

#: Vehicle defaults: Table 2 plus the inertias of docs/parameters.md (kg*m^2).
#: The inertias are fixed numbers; overriding m_s or m_b does not rescale them.
VEHICLE_DEFAULTS = dict(
    _TABLE2,
    I_s=_TABLE2["m_s"] * _TABLE2["l_f"] * _TABLE2["l_r"],
    I_b=_TABLE2["m_b"] * (1.5**2 + 0.2**2) / 12.0,
)

VEHICLE_KEYS = (
    "m_s",
    "m_u1",
    "m_u2",
    "m_b",
    "I_s",
    "I_b",
    "l_f",
    "l_r",
    "r_f",
    "r_r",
    "r_1",
    "r_2",
    "k_s1",
    "k_s2",
    "c_s1",
    "c_s2",
    "k_t1",
    "k_t2",
    "c_t1",
    "c_t2",
)

OUTPUT_KEYS = (
    "time",
    "battery.z",
    "battery.v",
    "battery.a",
    "battery.theta",
    "chassis.z",
    "chassis.a",
    "chassis.theta",
    "wheel.front.z",
    "wheel.rear.z",
    "road.front.height",
    "road.rear.height",
    "mount.front.deflection",
    "mount.rear.deflection",
    "mount.front.force",
    "mount.rear.force",
    "mount.front.current",
    "mount.rear.current",
    "mount.power",
    "mount.energy",
)


def with_overrides(defaults, overrides, what):
    """A copy of `defaults` with `overrides` (floats) applied; KeyError names
    any key that is not a `what` parameter."""
    out = dict(defaults)
    if overrides:
        unknown = set(overrides) - set(defaults)
        if unknown:
            raise KeyError(f"unknown {what} parameter(s): {sorted(unknown)}")
        out.update({key: float(value) for key, value in overrides.items()})
    return out


def vehicle_params(vehicle=None):
    """Vehicle parameter dict (SI): defaults overridden by `vehicle`."""
    return with_overrides(VEHICLE_DEFAULTS, vehicle, "vehicle")


#: Standard gravity g_n [m/s^2], for the static loads only (docs/model.md "Static loads").
STANDARD_GRAVITY = 9.80665

#: The outputs simulate() gives besides OUTPUT_KEYS: each tyre's static load plus its
#: linear dynamic force [N], negative where a unilateral tyre is off the road.
CONTACT_KEYS = ("tyre.front.contactIndicator", "tyre.rear.contactIndicator")

TYRE_CONTACTS = ("linear", "unilateral")


def static_tyre_loads(vehicle=None, mount="mre"):
    """Static loads (front, rear) [N] on the tyres, docs/model.md "Static loads": the battery's
    weight reaches the chassis through the mounts in the ratio r_2 : r_1 (half each when
    bolted), the suspensions carry chassis and battery in moment balance about the chassis
    CG, and each tyre carries its suspension and its wheel."""
    p = vehicle_params(vehicle)
    g = STANDARD_GRAVITY
    w_b = p["m_b"] * g
    if mount == "bolted":
        fm1 = fm2 = w_b / 2.0
    else:
        fm1 = w_b * p["r_2"] / (p["r_1"] + p["r_2"])
        fm2 = w_b * p["r_1"] / (p["r_1"] + p["r_2"])
    ft1 = ((p["m_s"] + p["m_b"]) * g * p["l_r"] - fm1 * p["r_f"] - fm2 * p["r_r"]) / (p["l_f"] + p["l_r"])
    ft1 += p["m_u1"] * g
    ft2 = (p["m_s"] + p["m_b"] + p["m_u1"] + p["m_u2"]) * g - ft1
    return ft1, ft2


def battery_cg_on_chassis(par):
    """Battery CG position x_b [m] on the chassis for the bolted pack (docs/bolted.md)."""
    return -(par["r_f"] + par["r_r"]) / 2.0


# --------------------------------------------------------------------------
# MRE element (docs/mre-mount.md)
# --------------------------------------------------------------------------


def mre_params(parameter_set: str, current: float) -> dict:
    """Per-pad MRE parameters at coil current `current` [A], in SI.

    Returns {"k0" N/m, "c0" N*s/m, "alpha" N, "beta" 1/m}. k0, c0 and beta are
    linear through the 1 A and 2 A values; alpha = alpha1 * I**p with
    p = log2(alpha2/alpha1), so alpha(0) = 0 (no field stiffening without field).
    """
    try:
        table = PARAMETER_SETS[parameter_set]
    except KeyError:
        raise ValueError(
            f"unknown parameter_set {parameter_set!r}; choose from {sorted(PARAMETER_SETS)}"
        ) from None
    current = float(current)
    if not 0.0 <= current <= I_MAX:
        raise ValueError(f"current {current} A outside the valid range [0, {I_MAX}] A")
    p1, p2 = table[1], table[2]
    out = {name: p1[name] + (current - 1.0) * (p2[name] - p1[name]) for name in ("k0", "c0", "beta")}
    exponent = math.log2(p2["alpha"] / p1["alpha"])
    out["alpha"] = p1["alpha"] * current**exponent if current > 0.0 else 0.0
    return out


def mre_pad_force(delta, delta_dot, params, sinh=np.sinh):
    """Force of one pad [N] for deflection [m] and deflection rate [m/s]; `sinh` = math_sinh is
    the faster choice on plain floats (inside a right-hand side)."""
    return params["k0"] * delta + params["c0"] * delta_dot + params["alpha"] * sinh(params["beta"] * delta)


# --------------------------------------------------------------------------
# Time-domain model
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class _Setup:
    """Everything that is constant over one simulation."""

    par: dict
    mre: bool  # True: 6-DOF MRBD; False: 4-DOF bolted (WOMRBD)
    n_pad: float
    amplitude: float  # m
    wavenumber: float  # 2*pi/wavelength, rad/m
    speed: float  # m/s
    x_b: float  # battery CG on the chassis (bolted), m
    profile: object = None  # a mrbd.road profile instead of the sine above
    unilateral: bool = False  # the tyres only push (tyre_contact = "unilateral")
    static: tuple = (0.0, 0.0)  # static tyre loads, N

    @property
    def ndof(self):
        return 6 if self.mre else 4

    @property
    def wheelbase(self):
        return self.par["l_f"] + self.par["l_r"]


def math_sinh(x):
    """math.sinh, but +/-inf beyond its range, as numpy's sinh: a trial step that the solver will
    reject may ask for a deflection far outside any physical one (the semi-active controller's
    switching over a long drive), and an exception there would end the integration instead of
    shrinking the step."""
    try:
        return math.sinh(x)
    except OverflowError:
        return math.copysign(math.inf, x)


def _evaluate(t, y, s, seg, xp):
    """Forces, accelerations and powers at time(s) t for state(s) y.

    Works on floats (xp = math, used inside the ODE right-hand side for speed)
    and on arrays with one column per time (xp = numpy, post-processing), so
    the integrated and the reported quantities come from the same equations.
    `seg` holds what is piecewise constant: rear wheel on the profile, MRE
    parameters at the current in force.
    """
    p = s.par
    n = s.ndof
    if s.mre:
        zu1, zu2, zs, ths, zb, thb = y[0:6]
        vu1, vu2, vs, ws, vb, wb = y[6:12]
    else:
        zu1, zu2, zs, ths = y[0:4]
        vu1, vu2, vs, ws = y[4:8]

    # Road (docs/road.md). The front wheel is on the profile from t = 0; the rear
    # one from t = L/v, which is always a segment boundary, so no branch on
    # the sign of x is needed here (it would smear the kink by round-off).
    k, A, v = s.wavenumber, s.amplitude, s.speed
    if s.profile is not None:
        # Each tyre on the piece of the profile it is on for the whole segment.
        zr1, slope1 = s.profile.height(v * t, seg["pieces"][0])
        zr2, slope2 = s.profile.height(v * t - s.wheelbase, seg["pieces"][1])
        vr1, vr2 = v * slope1, v * slope2
    else:
        ph1 = k * v * t
        zr1 = A * xp.sin(ph1)
        vr1 = A * k * v * xp.cos(ph1)
        if seg["rear_on"]:
            ph2 = k * (v * t - s.wheelbase)
            zr2 = A * xp.sin(ph2)
            vr2 = A * k * v * xp.cos(ph2)
        else:
            zr2 = 0.0 * t
            vr2 = 0.0 * t

    # Tyres act on the wheels.
    dt1, dt1d = zr1 - zu1, vr1 - vu1
    dt2, dt2d = zr2 - zu2, vr2 - vu2
    Ft1 = p["k_t1"] * dt1 + p["c_t1"] * dt1d
    Ft2 = p["k_t2"] * dt2 + p["c_t2"] * dt2d
    # Static load plus dynamic force: the total force, while it is positive.
    g1, g2 = s.static[0] + Ft1, s.static[1] + Ft2
    # The same for the spring part alone: where it crosses zero the audit's tyre potential has a kink.
    h1, h2 = s.static[0] + p["k_t1"] * dt1, s.static[1] + p["k_t2"] * dt2
    # The spring's part of the force, a function of the deflection alone (its potential in
    # the energy audit); the rest is the tyre's dissipation.
    Fe1, Fe2 = p["k_t1"] * dt1, p["k_t2"] * dt2
    if s.unilateral:
        # The tyre only pushes: the dynamic force never falls below minus the static load.
        floor = max if xp is math else np.maximum
        Ft1, Ft2 = floor(Ft1, -s.static[0]), floor(Ft2, -s.static[1])
        Fe1, Fe2 = floor(Fe1, -s.static[0]), floor(Fe2, -s.static[1])
    # Suspensions: wheel minus chassis point (front at +l_f, rear at -l_r).
    ds1, ds1d = zu1 - (zs - p["l_f"] * ths), vu1 - (vs - p["l_f"] * ws)
    ds2, ds2d = zu2 - (zs + p["l_r"] * ths), vu2 - (vs + p["l_r"] * ws)
    Fs1 = p["k_s1"] * ds1 + p["c_s1"] * ds1d
    Fs2 = p["k_s2"] * ds2 + p["c_s2"] * ds2d

    out = {
        "zr1": zr1,
        "zr2": zr2,
        "vr1": vr1,
        "vr2": vr2,
        "Ft1": Ft1,
        "Ft2": Ft2,
        "g1": g1,
        "g2": g2,
        "h1": h1,
        "h2": h2,
        "Fe1": Fe1,
        "Fe2": Fe2,
        "Fs1": Fs1,
        "Fs2": Fs2,
        "dt1": dt1,
        "dt2": dt2,
        "dt1d": dt1d,
        "dt2d": dt2d,
        "ds1": ds1,
        "ds2": ds2,
        "ds1d": ds1d,
        "ds2d": ds2d,
    }

    au1 = (Ft1 - Fs1) / p["m_u1"]
    au2 = (Ft2 - Fs2) / p["m_u2"]
    if s.mre:
        # Mounts: chassis point (both behind the CG) minus battery point.
        d1 = (zs + p["r_f"] * ths) - (zb - p["r_1"] * thb)
        d2 = (zs + p["r_r"] * ths) - (zb + p["r_2"] * thb)
        d1d = (vs + p["r_f"] * ws) - (vb - p["r_1"] * wb)
        d2d = (vs + p["r_r"] * ws) - (vb + p["r_2"] * wb)
        # One parameter dict for both mounts, or a (front, rear) pair when
        # each mount has its own coil current (mrbd.controller_reference).
        m1, m2 = seg["mre"] if isinstance(seg["mre"], tuple) else (seg["mre"],) * 2
        sinh = math_sinh if xp is math else np.sinh
        F1 = s.n_pad * (m1["k0"] * d1 + m1["c0"] * d1d + m1["alpha"] * sinh(m1["beta"] * d1))
        F2 = s.n_pad * (m2["k0"] * d2 + m2["c0"] * d2d + m2["alpha"] * sinh(m2["beta"] * d2))
        as_ = (Fs1 + Fs2 - F1 - F2) / p["m_s"]
        als = (-p["l_f"] * Fs1 + p["l_r"] * Fs2 - p["r_f"] * F1 - p["r_r"] * F2) / p["I_s"]
        ab = (F1 + F2) / p["m_b"]
        alb = (-p["r_1"] * F1 + p["r_2"] * F2) / p["I_b"]
        out.update(
            d1=d1,
            d2=d2,
            d1d=d1d,
            d2d=d2d,
            F1=F1,
            F2=F2,
            P_mount=s.n_pad * (m1["c0"] * d1d * d1d + m2["c0"] * d2d * d2d),
        )
        acc = (au1, au2, as_, als, ab, alb)
    else:
        # Chassis + rigidly attached battery: coupled 2x2 mass matrix, solved
        # by Cramer's rule so that floats and arrays go through the same code.
        xb = s.x_b
        Mzz = p["m_s"] + p["m_b"]
        Mzt = -p["m_b"] * xb
        Mtt = p["I_s"] + p["I_b"] + p["m_b"] * xb * xb
        fz = Fs1 + Fs2
        ft = -p["l_f"] * Fs1 + p["l_r"] * Fs2
        det = Mzz * Mtt - Mzt * Mzt
        as_ = (Mtt * fz - Mzt * ft) / det
        als = (Mzz * ft - Mzt * fz) / det
        ab = as_ - xb * als
        alb = als
        # Bolt reactions on the battery: m_b*ab = F1 + F2, I_b*alb = -r1 F1 + r2 F2.
        r1, r2 = p["r_1"], p["r_2"]
        F1 = (r2 * p["m_b"] * ab - p["I_b"] * alb) / (r1 + r2)
        F2 = (r1 * p["m_b"] * ab + p["I_b"] * alb) / (r1 + r2)
        zero = 0.0 * t
        out.update(d1=zero, d2=zero, d1d=zero, d2d=zero, F1=F1, F2=F2, P_mount=zero)
        acc = (au1, au2, as_, als)
    out["acc"] = acc
    out["ab"], out["alb"], out["as"], out["als"] = ab, alb, as_, als
    assert len(acc) == n
    return out


def _rhs_factory(s, seg, audit):
    """ODE right-hand side for one segment.

    State: [q (ndof), q_dot (ndof), E_mount (mre only),
            (audit only) W_road, D_tyre, D_suspension].
    """
    n = s.ndof
    p = s.par

    def rhs(t, y):
        yl = y.tolist()  # plain floats: much faster than numpy scalars here
        ev = _evaluate(t, yl, s, seg, math)
        d = yl[n : 2 * n] + list(ev["acc"])
        if s.mre:
            d.append(ev["P_mount"])
        if audit:
            d.append(ev["Ft1"] * ev["vr1"] + ev["Ft2"] * ev["vr2"])
            # (F - F_spring) * deflection rate: c_t * rate^2 on the road; >= 0 off it too.
            d.append((ev["Ft1"] - ev["Fe1"]) * ev["dt1d"] + (ev["Ft2"] - ev["Fe2"]) * ev["dt2d"])
            d.append(p["c_s1"] * ev["ds1d"] ** 2 + p["c_s2"] * ev["ds2d"] ** 2)
        return d

    return rhs


def _make_setup(speed, mount, n_pad, amplitude, wavelength, vehicle, road=None, tyre_contact="linear"):
    if mount not in ("mre", "bolted"):
        raise ValueError(f"mount must be 'mre' or 'bolted', not {mount!r}")
    if tyre_contact not in TYRE_CONTACTS:
        raise ValueError(f"tyre_contact must be 'linear' or 'unilateral', not {tyre_contact!r}")
    speed = float(speed)
    if not speed >= 0.0 or not math.isfinite(speed):
        raise ValueError("speed must be finite and >= 0 m/s")
    if not wavelength > 0.0:
        raise ValueError("wavelength must be > 0 m")
    if not n_pad > 0:
        raise ValueError("n_pad must be > 0")
    par = vehicle_params(vehicle)
    return _Setup(
        par=par,
        mre=(mount == "mre"),
        n_pad=float(n_pad),
        amplitude=float(amplitude),
        wavenumber=2.0 * math.pi / wavelength,
        speed=speed,
        x_b=battery_cg_on_chassis(par),
        profile=road,
        unilateral=(tyre_contact == "unilateral"),
        static=static_tyre_loads(par, mount),
    )


def _current_at(t, current, schedule):
    """Current [A] in force at time t (steps are right-continuous)."""
    value = current
    for t_switch, new in schedule:
        if t_switch <= t:
            value = new
    return value


def _integrate(
    t_eval,
    speed,
    mount,
    current,
    parameter_set,
    n_pad,
    amplitude,
    wavelength,
    vehicle,
    current_schedule,
    rtol,
    atol,
    audit,
    road=None,
    tyre_contact="linear",
):
    """Integrate piecewise; with the unilateral tyre, each segment is cut again at each
    contact change (a root of a contact indicator), so no step straddles its kink.

    Returns (setup, unique sorted times, states at them, segment of each
    time, inverse index mapping the unique times back to t_eval).
    """
    s = _make_setup(speed, mount, n_pad, amplitude, wavelength, vehicle, road, tyre_contact)
    t_eval = np.asarray(t_eval, dtype=float)
    if t_eval.ndim != 1 or t_eval.size == 0:
        raise ValueError("t_eval must be a non-empty 1-D array")
    if not np.all(np.isfinite(t_eval)) or t_eval.min() < 0.0:
        raise ValueError("t_eval must be finite and >= 0 s (the run starts at 0)")

    schedule = sorted(((float(ts), float(c)) for ts, c in (current_schedule or [])), key=lambda pair: pair[0])
    for c in [current] + [c for _, c in schedule]:
        mre_params(parameter_set, c)  # validates set name and current range

    t_end = float(t_eval.max())
    breaks = {ts for ts, _ in schedule}
    t_entry = s.wheelbase / s.speed if s.speed > 0.0 else math.inf
    breaks.add(t_entry)
    # A profile's kinks: each tyre's arrival at each breakpoint.
    lags = (0.0, s.wheelbase)
    kinks = (
        []
        if road is None or s.speed == 0.0
        else [(b + lag) / s.speed for lag in lags for b in road.breakpoints if b + lag > 0.0]
    )
    breaks.update(kinks)
    edges = [0.0] + sorted(b for b in breaks if 0.0 < b < t_end) + [t_end]
    if t_end > 0.0 and t_end in breaks:
        # A switch exactly at the last output time still applies there:
        # a zero-length final segment carries the new inputs.
        edges.append(t_end)

    n_state = 2 * s.ndof + (1 if s.mre else 0) + (3 if audit else 0)
    uniq, inverse = np.unique(t_eval, return_inverse=True)
    y_out = np.zeros((n_state, uniq.size))
    seg_of_point = [None] * uniq.size
    y0 = np.zeros(n_state)
    # At rest every tyre carries its static load; the last two are the audit's spring parts.
    on_road = [True, True, True, True]
    contact_changes = []  # (time, tyre, on the road after it)

    for i in range(len(edges) - 1):  # t_end = 0 gives the single empty [0, 0]
        a, b = edges[i], edges[i + 1]
        last = i == len(edges) - 2
        cur = _current_at(a, current, schedule)
        seg = {"rear_on": a >= t_entry, "current": cur, "mre": mre_params(parameter_set, cur)}
        if road is not None:
            # Breakpoints passed by the segment's start, compared as times (the
            # very floats of the edges): behind the start, or arrived by a.
            seg["pieces"] = tuple(
                sum(
                    1
                    for b in road.breakpoints
                    if b + lag <= 0.0 or (s.speed > 0.0 and (b + lag) / s.speed <= a)
                )
                for lag in lags
            )
        # A point on a boundary belongs to the later segment (right-continuous
        # inputs), except the final time.
        mask = (uniq >= a) & ((uniq <= b) if last else (uniq < b))
        idx = np.nonzero(mask)[0]
        for j in idx:
            seg_of_point[j] = seg
        if b <= a:
            y_out[:, idx] = y0[:, None]
            continue
        pts = uniq[idx]
        te = pts if (pts.size and pts[-1] == b) else np.append(pts, b)
        rhs = _rhs_factory(s, seg, audit)
        events = _contact_events(s, seg, on_road, audit) if s.unilateral else None
        t_from, done = a, 0
        while True:
            sol = solve_ivp(
                rhs, (t_from, b), y0, method="DOP853", t_eval=te[done:], rtol=rtol, atol=atol, events=events
            )
            if sol.status == -1:
                raise RuntimeError(f"integration failed on [{t_from}, {b}]: {sol.message}")
            n_new = min(sol.t.size, idx.size - done)
            y_out[:, idx[done : done + n_new]] = sol.y[:, :n_new]
            done += sol.t.size
            if sol.status == 0:
                y0 = sol.y[:, -1].copy()
                break
            # A tyre left the road or touched it again: go on from there, watching it the other way.
            hit = min(
                (i for i in range(len(events)) if sol.t_events[i].size), key=lambda i: sol.t_events[i][0]
            )
            t_from, y0 = float(sol.t_events[hit][0]), sol.y_events[hit][0].copy()
            on_road[hit] = not on_road[hit]
            if hit < 2:
                contact_changes.append((t_from, hit, on_road[hit]))
            events = _contact_events(s, seg, on_road, audit)

    return s, uniq, y_out, seg_of_point, inverse, contact_changes


def _contact_events(s, seg, on_road, audit):
    """solve_ivp's terminal events: each tyre's contact indicator (static load plus linear
    dynamic force), watched falling while the tyre is on the road and rising while it is off;
    for the energy audit also each spring part's (static load plus k_t times the deflection),
    where the audit's tyre potential has its kink."""
    keys = ("g1", "g2", "h1", "h2") if audit else ("g1", "g2")

    def indicator(i):
        def g(t, y):
            return _evaluate(t, y.tolist(), s, seg, math)[keys[i]]

        g.terminal = True
        g.direction = -1.0 if on_road[i] else 1.0
        return g

    return [indicator(i) for i in range(len(keys))]


def _post_process(s, times, y, segs):
    """Evaluate the model equations column-wise, one group per segment."""
    groups = {}
    for j, seg in enumerate(segs):
        groups.setdefault(id(seg), (seg, []))[1].append(j)
    results = {}
    for seg, cols in groups.values():
        cols = np.asarray(cols)
        ev = _evaluate(times[cols], y[:, cols], s, seg, np)
        results[id(seg)] = (cols, ev, seg)
    return results


def simulate(
    t_eval,
    speed=20 / 3.6,
    mount="mre",
    current=2.0,
    parameter_set="optimized",
    n_pad=2,
    amplitude=0.035,
    wavelength=2.0,
    vehicle=None,
    current_schedule=None,
    rtol=1e-11,
    atol=1e-13,
    road=None,
    tyre_contact="linear",
):
    """Time response over the sinusoidal road (docs/model.md, docs/road.md),
    or over `road`, a profile of mrbd.road (Sine, Iso8608, Bump) instead.
    tyre_contact: "linear" (the paper's) or "unilateral" (the tyres only push).

    t_eval [s] (>= 0, any order), speed [m/s], current [A] in [0, 2],
    amplitude and wavelength [m], vehicle: dict overriding VEHICLE_KEYS,
    current_schedule: [(t_switch s, current A), ...] stepwise changes.
    Returns a dict of numpy arrays (length of t_eval) keyed by OUTPUT_KEYS and CONTACT_KEYS:
    z in m, v in m/s, a in m/s^2, theta in rad (positive nose-down),
    deflection in m, force in N (on the battery, upward), current in A,
    power in W, energy in J.
    """
    s, uniq, y, segs, inverse, _ = _integrate(
        t_eval,
        speed,
        mount,
        current,
        parameter_set,
        n_pad,
        amplitude,
        wavelength,
        vehicle,
        current_schedule,
        rtol,
        atol,
        audit=False,
        road=road,
        tyre_contact=tyre_contact,
    )
    nu = uniq.size
    cols_out = {key: np.zeros(nu) for key in OUTPUT_KEYS + CONTACT_KEYS}
    cols_out["time"] = uniq.copy()
    for cols, ev, seg in _post_process(s, uniq, y, segs).values():
        for key, val in _output_values(s, y[:, cols], ev, seg).items():
            cols_out[key][cols] = val
    return {key: val[inverse] for key, val in cols_out.items()}


def _output_values(s, yc, ev, seg):
    """OUTPUT_KEYS but "time" from states yc (one column per time, or a single
    state vector) and their _evaluate() results ev, in segment seg."""
    n = s.ndof
    shape = np.shape(yc[0])
    if s.mre:
        zb, thb, vb = yc[4], yc[5], yc[6 + 4]
        cur = np.full(shape, seg["current"])
        energy = yc[2 * n]
    else:
        zb = yc[2] - s.x_b * yc[3]
        thb = yc[3]
        vb = yc[n + 2] - s.x_b * yc[n + 3]
        cur = np.zeros(shape)
        energy = np.zeros(shape)
    return {
        "battery.z": zb,
        "battery.v": vb,
        "battery.a": ev["ab"],
        "battery.theta": thb,
        "chassis.z": yc[2],
        "chassis.a": ev["as"],
        "chassis.theta": yc[3],
        "wheel.front.z": yc[0],
        "wheel.rear.z": yc[1],
        "road.front.height": ev["zr1"],
        "road.rear.height": ev["zr2"],
        "mount.front.deflection": ev["d1"],
        "mount.rear.deflection": ev["d2"],
        "mount.front.force": ev["F1"],
        "mount.rear.force": ev["F2"],
        "mount.front.current": cur,
        "mount.rear.current": cur,
        "mount.power": ev["P_mount"],
        "mount.energy": energy,
        "tyre.front.contactIndicator": ev["g1"],
        "tyre.rear.contactIndicator": ev["g2"],
    }


def energy_budget(t_eval, **kwargs):
    """Energy audit [J] of a run with the same arguments as simulate().

    Integrates the road work through the tyres and the tyre and suspension
    dissipation alongside the motion. Returns arrays over t_eval: "road_work",
    "kinetic", "potential" (tyres, suspensions, mounts incl. the sinh term's
    alpha*(cosh(beta*d)-1)/beta), "dissipated_tyre", "dissipated_suspension",
    "dissipated_mount" and "residual" = road_work - kinetic - potential -
    dissipation. Mount potential uses the current in force, so with a
    current_schedule the balance jumps at each switch (stiffness changes at
    fixed deflection); use it with a constant current.
    """
    args = dict(
        speed=20 / 3.6,
        mount="mre",
        current=2.0,
        parameter_set="optimized",
        n_pad=2,
        amplitude=0.035,
        wavelength=2.0,
        vehicle=None,
        current_schedule=None,
        rtol=1e-11,
        atol=1e-13,
        road=None,
        tyre_contact="linear",
    )
    unknown = set(kwargs) - set(args)
    if unknown:
        raise TypeError(f"unexpected argument(s) {sorted(unknown)}")
    args.update(kwargs)
    s, uniq, y, segs, inverse, _ = _integrate(t_eval, audit=True, **args)
    p = s.par
    n = s.ndof
    out = {
        key: np.zeros(uniq.size)
        for key in (
            "road_work",
            "kinetic",
            "potential",
            "dissipated_tyre",
            "dissipated_suspension",
            "dissipated_mount",
        )
    }
    for cols, ev, seg in _post_process(s, uniq, y, segs).values():
        yc = y[:, cols]
        qd = yc[n : 2 * n]
        pot = _tyre_potential(ev["dt1"], p["k_t1"], s.static[0], s.unilateral)
        pot += _tyre_potential(ev["dt2"], p["k_t2"], s.static[1], s.unilateral)
        pot += 0.5 * (p["k_s1"] * ev["ds1"] ** 2 + p["k_s2"] * ev["ds2"] ** 2)
        kin = 0.5 * (p["m_u1"] * qd[0] ** 2 + p["m_u2"] * qd[1] ** 2)
        if s.mre:
            kin += 0.5 * (
                p["m_s"] * qd[2] ** 2 + p["I_s"] * qd[3] ** 2 + p["m_b"] * qd[4] ** 2 + p["I_b"] * qd[5] ** 2
            )
            m = seg["mre"]
            for d in (ev["d1"], ev["d2"]):
                # alpha*(cosh(bd)-1)/b written as 2*sinh^2(bd/2) to avoid cancellation.
                sinh_pot = (2.0 * m["alpha"] / m["beta"]) * np.sinh(m["beta"] * d / 2) ** 2
                pot += s.n_pad * (0.5 * m["k0"] * d**2 + sinh_pot)
            e_mount = yc[2 * n]
            extra = yc[2 * n + 1 :]
        else:
            # Kinetic energy written body by body (not via the lumped matrix)
            # so the audit also checks the bolted mass matrix.
            vb = qd[2] - s.x_b * qd[3]
            kin += 0.5 * (
                p["m_s"] * qd[2] ** 2 + p["I_s"] * qd[3] ** 2 + p["m_b"] * vb**2 + p["I_b"] * qd[3] ** 2
            )
            e_mount = np.zeros(cols.size)
            extra = yc[2 * n :]
        out["road_work"][cols] = extra[0]
        out["dissipated_tyre"][cols] = extra[1]
        out["dissipated_suspension"][cols] = extra[2]
        out["dissipated_mount"][cols] = e_mount
        out["kinetic"][cols] = kin
        out["potential"][cols] = pot
    out["residual"] = (
        out["road_work"]
        - out["kinetic"]
        - out["potential"]
        - out["dissipated_tyre"]
        - out["dissipated_suspension"]
        - out["dissipated_mount"]
    )
    return {key: val[inverse] for key, val in out.items()}


def _tyre_potential(d, k, static, unilateral):
    """Potential [J] of the tyre's spring part at deflection d (road minus wheel): k d^2 / 2,
    and unilateral, below d = -static/k (where the spring force would pull harder than the
    static load) the work of the constant force -static: continuous, a function of d alone."""
    quadratic = 0.5 * k * d**2
    if not unilateral:
        return quadratic
    d0 = -static / k
    return np.where(d >= d0, quadratic, 0.5 * k * d0**2 - static * (d - d0))


# --------------------------------------------------------------------------
# Linear analysis (docs/linear-analysis.md)
# --------------------------------------------------------------------------


def linear_matrices(mount="mre", current=2.0, parameter_set="optimized", n_pad=2, vehicle=None):
    """Linearised M [kg, kg*m, kg*m^2], C [N*s/m ...], K [N/m ...].

    DOF order [z_u1, z_u2, z_s, theta_s, z_b, theta_b] (first four for
    "bolted"). Assembled element by element as k * a a^T, where a is the
    element's deflection gradient, independently of the ODE right-hand side.
    Each pad's stiffness is k0 + alpha*beta (sinh linearised at 0).
    """
    if mount not in ("mre", "bolted"):
        raise ValueError(f"mount must be 'mre' or 'bolted', not {mount!r}")
    p = vehicle_params(vehicle)
    n = 6 if mount == "mre" else 4
    M = np.zeros((n, n))
    C = np.zeros((n, n))
    K = np.zeros((n, n))

    def add(k, c, a):
        a = np.asarray(a, dtype=float)
        K[:, :] += k * np.outer(a, a)
        C[:, :] += c * np.outer(a, a)

    # Deflection gradients over [z_u1, z_u2, z_s, th_s, z_b, th_b] (truncated).
    add(p["k_t1"], p["c_t1"], [-1, 0, 0, 0, 0, 0][:n])  # z_r1 - z_u1
    add(p["k_t2"], p["c_t2"], [0, -1, 0, 0, 0, 0][:n])  # z_r2 - z_u2
    add(p["k_s1"], p["c_s1"], [1, 0, -1, p["l_f"], 0, 0][:n])
    add(p["k_s2"], p["c_s2"], [0, 1, -1, -p["l_r"], 0, 0][:n])
    M[0, 0], M[1, 1] = p["m_u1"], p["m_u2"]
    M[2, 2], M[3, 3] = p["m_s"], p["I_s"]
    if mount == "mre":
        m = mre_params(parameter_set, current)
        k_pad = n_pad * (m["k0"] + m["alpha"] * m["beta"])
        c_pad = n_pad * m["c0"]
        add(k_pad, c_pad, [0, 0, 1, p["r_f"], -1, p["r_1"]])
        add(k_pad, c_pad, [0, 0, 1, p["r_r"], -1, -p["r_2"]])
        M[4, 4], M[5, 5] = p["m_b"], p["I_b"]
    else:
        # Rigid battery: [z_b, th_b] = T [z_s, th_s]; its mass adds T^T Mb T.
        xb = battery_cg_on_chassis(p)
        T = np.array([[1.0, -xb], [0.0, 1.0]])
        M[2:4, 2:4] += T.T @ np.diag([p["m_b"], p["I_b"]]) @ T
    return M, C, K


def _road_input(f_hz, speed, vehicle, n):
    """Tyre input columns B (n x len(f)) for unit front road amplitude."""
    p = vehicle_params(vehicle)
    if not speed > 0.0:
        raise ValueError("frequency_response needs speed > 0 m/s")
    w = 2.0 * np.pi * np.atleast_1d(np.asarray(f_hz, dtype=float))
    zr2 = np.exp(-1j * w * (p["l_f"] + p["l_r"]) / speed)
    B = np.zeros((n, w.size), dtype=complex)
    B[0] = p["k_t1"] + 1j * w * p["c_t1"]
    B[1] = (p["k_t2"] + 1j * w * p["c_t2"]) * zr2
    return w, B, p


def frequency_response(
    f_hz, speed, mount="mre", current=2.0, parameter_set="optimized", n_pad=2, vehicle=None
):
    """Complex battery heave Z_b [m per m of road amplitude] at f_hz [Hz].

    Front input Z_r1 = 1, rear Z_r2 = exp(-j w L / v) (speed in m/s). The
    steady state of simulate() with small amplitude A is A*Im(Z_b e^{jwt}),
    because z_r1 = A sin(wt) = A Im(e^{jwt}).
    """
    M, C, K = linear_matrices(mount, current, parameter_set, n_pad, vehicle)
    n = M.shape[0]
    w, B, p = _road_input(f_hz, speed, vehicle, n)
    zb = np.empty(w.size, dtype=complex)
    for i, wi in enumerate(w):
        Z = np.linalg.solve(-(wi**2) * M + 1j * wi * C + K, B[:, i])
        zb[i] = Z[4] if n == 6 else Z[2] - battery_cg_on_chassis(p) * Z[3]
    return zb if np.ndim(f_hz) else zb[0]


def transmissibility(f_hz, speed, **kwargs):
    """Road-referenced battery transmissibility T_b (Eq. 40), dimensionless."""
    return np.abs(frequency_response(f_hz, speed, **kwargs)) / math.sqrt(2.0)


def modal_analysis(mount="mre", current=2.0, parameter_set="optimized", n_pad=2, vehicle=None):
    """Undamped natural frequencies f_n [Hz] (ascending) and damping ratios.

    zeta = -Re(s)/|s| from the first-order state matrix; each damped mode is
    matched to an undamped mode shape by the largest modal assurance criterion.
    Returns (f_n, zeta, f_damped_abs) with f_damped_abs = |s|/(2*pi) in Hz.
    """
    M, C, K = linear_matrices(mount, current, parameter_set, n_pad, vehicle)
    n = M.shape[0]
    lam, phi = eigh(K, M)
    f_n = np.sqrt(lam) / (2.0 * np.pi)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    s, vec = eig(A)
    keep = s.imag > 0  # one of each conjugate pair (all modes are underdamped here)
    s, shapes = s[keep], vec[:n, keep]
    if s.size != n:
        raise RuntimeError("overdamped modes present; matching not implemented")
    mac = np.abs(phi.T @ M @ shapes) ** 2 / (
        np.einsum("ij,ij->j", phi, M @ phi)[:, None]
        * np.real(np.einsum("ij,ij->j", shapes.conj(), M @ shapes))[None, :]
    )
    rows, cols = linear_sum_assignment(-mac)
    order = cols[np.argsort(rows)]
    s = s[order]
    return f_n, -s.real / np.abs(s), np.abs(s) / (2.0 * np.pi)


# --------------------------------------------------------------------------

if __name__ == "__main__":
    t = np.arange(20001) * 1e-3  # 0 .. 20 s at 1 ms, exact grid points
    t0 = _time.perf_counter()
    res = simulate(t, speed=20 / 3.6, mount="mre", current=2.0, parameter_set="optimized")
    runtime = _time.perf_counter() - t0
    print("20 km/h, mre, 2 A, optimized, A = 0.035 m, lambda = 2 m")
    print(f"{'t [s]':>6} {'battery.z [m]':>22} {'battery.a [m/s^2]':>22} {'mount.front.force [N]':>24}")
    for ti in (1.0, 2.0, 5.0, 10.0):
        i = int(round(ti * 1000))
        print(
            f"{t[i]:6.1f} {res['battery.z'][i]:22.12e} {res['battery.a'][i]:22.12e} "
            f"{res['mount.front.force'][i]:24.12e}"
        )
    print(f"runtime of one 20 s simulation (20001 output points): {runtime:.3f} s")
