"""Independent reference of the full car (docs/full-car.md): a chassis that heaves, pitches and
rolls on four wheels, and a battery pack that heaves, pitches and rolls on four MRE pads (or is
bolted to the chassis).

Written from docs/full-car.md and the half-car pages it refers to, without looking at the FMU
sources. What the full car shares with the half car is imported, not written again: the pad law
and the current rule (mrbd.reference, mrbd.controller_reference.current_rule), the controller's
sliding surface, demand, adaptation and on-off command (mrbd.controller_reference), the road
profiles (mrbd.road).

Everything is SI: m, s, kg, N, rad, A, J, W. Motions are measured from static equilibrium and every
mechanical state starts at zero. Corners (wheels, suspensions, tyres, pads) are in the order
frontLeft, frontRight, rearLeft, rearRight; y points to the left, roll phi is positive left side up.

State on the MRE pads: [q (10), q' (10), E_pads, (controller) rho_hat, g_hat (4), I_1..I_4,
(audit) W_road, D_tyre, D_suspension], q = [z_u1..z_u4, z_s, theta_s, phi_s, z_b, theta_b, phi_b].
Bolted: [q (7), q' (7), (audit) ...], q = [z_u1..z_u4, z_s, theta_s, phi_s].

Public API:
    CORNERS, VEHICLE_DEFAULTS, OUTPUT_KEYS (passive, on the pads), output_keys(mount, mode)
    simulate(t_eval, speed, mount, mode, current, command, control, parameter_set, road,
             vehicle, n_pad, tyre_contact, rtol, atol, audit)
    static_loads(vehicle=None, mount="mre")                   (4 corners, N)
    half_car_parameters(vehicle=None, n_pad=2)                (docs/full-car.md "The half car as a
                                                               special case": simulate's vehicle, n_pad)
    bolt_reaction_matrix(vehicle=None)                        (the battery's 3 equations in the 4 bolts)
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from mrbd import controller_reference as cr
from mrbd import reference as rm
from mrbd import road as roads

CORNERS = ("frontLeft", "frontRight", "rearLeft", "rearRight")
I_MAX = rm.I_MAX

#: The full car's parameters by their FMU names, defaults of docs/full-car.md: the bodies as the
#: half car's, each corner half of the half car's axle values, and the lateral dimension.
VEHICLE_DEFAULTS = {
    "vehicle.m_s": 850.0,
    "vehicle.I_s": 850.0 * 1.13 * 1.12,
    "vehicle.I_sx": 850.0 * (1.8**2 + 0.6**2) / 12.0,  # 255 kg m^2
    "vehicle.m_b": 200.0,
    "vehicle.I_b": 200.0 * (1.5**2 + 0.2**2) / 12.0,
    "vehicle.I_bx": 200.0 * (1.2**2 + 0.2**2) / 12.0,  # 24.667 kg m^2
    "vehicle.l_f": 1.13,
    "vehicle.l_r": 1.12,
    "vehicle.r_f": 0.887,
    "vehicle.r_r": 1.392,
    "vehicle.r_1": 0.265,
    "vehicle.r_2": 0.265,
    "vehicle.t_f": 1.55,
    "vehicle.t_r": 1.55,
    "vehicle.y_p": 0.5,
    "vehicle.front.m_u": 15.0,
    "vehicle.rear.m_u": 15.0,
    "vehicle.front.k_s": 8000.0,
    "vehicle.rear.k_s": 8000.0,
    "vehicle.front.c_s": 1250.0,
    "vehicle.rear.c_s": 750.0,
    "vehicle.front.k_t": 45000.0,
    "vehicle.rear.k_t": 80000.0,
    "vehicle.front.c_t": 90.0,
    "vehicle.rear.c_t": 65.0,
}

# The half car's bodies and geometry keep their names and values (docs/full-car.md).
_SAME_AS_HALF_CAR = ("m_s", "I_s", "m_b", "I_b", "l_f", "l_r", "r_f", "r_r", "r_1", "r_2")
# Half-car axle value -> full-car per-corner value (half of it).
_AXLE_TO_CORNER = {
    "m_u1": "vehicle.front.m_u",
    "m_u2": "vehicle.rear.m_u",
    "k_s1": "vehicle.front.k_s",
    "k_s2": "vehicle.rear.k_s",
    "c_s1": "vehicle.front.c_s",
    "c_s2": "vehicle.rear.c_s",
    "k_t1": "vehicle.front.k_t",
    "k_t2": "vehicle.rear.k_t",
    "c_t1": "vehicle.front.c_t",
    "c_t2": "vehicle.rear.c_t",
}


def half_car_parameters(vehicle=None, n_pad=2):
    """The full car that is the half car with `vehicle` (mrbd.reference's keys, e.g. "k_s1") and
    n_pad pads per mount, by docs/full-car.md "The half car as a special case": the same bodies
    and geometry, each corner half of its axle's wheel mass, suspension and tyre, and half the pads
    (a left and a right one per mount). Returns simulate()'s keywords {"vehicle": ..., "n_pad": ...};
    the lateral parameters (tracks, roll inertias, y_p) keep their defaults, which the heave and
    pitch do not depend on when both sides see the same road."""
    half = rm.vehicle_params(vehicle)
    full = {f"vehicle.{key}": half[key] for key in _SAME_AS_HALF_CAR}
    full.update({name: half[key] / 2.0 for key, name in _AXLE_TO_CORNER.items()})
    return {"vehicle": full, "n_pad": n_pad / 2.0}


def vehicle_params(vehicle=None):
    """The full car's parameter dict (FMU names, SI): VEHICLE_DEFAULTS overridden by `vehicle`."""
    return rm.with_overrides(VEHICLE_DEFAULTS, vehicle, "full-car vehicle")


def static_loads(vehicle=None, mount="mre"):
    """Static tyre loads [N] of the four corners (docs/full-car.md "Static loads"): the battery's
    weight reaches the chassis through the front and rear pads in the ratio r_2 : r_1 (half each
    when bolted, the battery midway), the suspensions carry chassis and battery in moment balance
    about the chassis CG, left and right equal, and each tyre carries its wheel too."""
    p = vehicle_params(vehicle)
    g = rm.STANDARD_GRAVITY
    if mount == "bolted":
        fm1 = fm2 = p["vehicle.m_b"] * g / 2.0
    else:
        r1, r2 = p["vehicle.r_1"], p["vehicle.r_2"]
        fm1 = p["vehicle.m_b"] * g * r2 / (r1 + r2)
        fm2 = p["vehicle.m_b"] * g * r1 / (r1 + r2)
    body = (p["vehicle.m_s"] + p["vehicle.m_b"]) * g
    front_axle = (body * p["vehicle.l_r"] - fm1 * p["vehicle.r_f"] - fm2 * p["vehicle.r_r"]) / (
        p["vehicle.l_f"] + p["vehicle.l_r"]
    )
    front = 0.5 * front_axle + p["vehicle.front.m_u"] * g
    rear = 0.5 * body + p["vehicle.front.m_u"] * g + p["vehicle.rear.m_u"] * g - front
    return front, front, rear, rear


def bolt_reaction_matrix(vehicle=None):
    """The bolted battery's three equations in the four bolt forces (docs/full-car.md "Bolted
    pack"): rows force, pitch moment (-xi F), roll moment (y F); A @ F = (m_b a_b, I_b alpha_b,
    I_bx rollAcceleration_b)."""
    p = vehicle_params(vehicle)
    r1, r2, yp = p["vehicle.r_1"], p["vehicle.r_2"], p["vehicle.y_p"]
    xi = (r1, r1, -r2, -r2)
    eta = (yp, -yp, yp, -yp)
    return np.array([[1.0] * 4, [-x for x in xi], list(eta)])


# --------------------------------------------------------------------------
# Roads per tyre (docs/full-car.md "Roads")
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class _Track:
    """What one tyre drives over: `profile` (a mrbd.road profile, or None: flat) shifted by
    `shift` metres along the road, z(x) = profile(x - shift)."""

    profile: object = None
    shift: float = 0.0


def _tracks(road):
    """(left track, right track) for the road dict, or ("external", 8 callables)."""
    road = dict(road or {})
    profile = road.pop("profile", "sine")
    if profile == "sine":
        amplitude = road.pop("amplitude", 0.035)
        wavelength = road.pop("wavelength", 2.0)
        phase = float(road.pop("phase_left_right", 0.0))
        if not 0.0 <= phase < 2.0 * math.pi:
            raise ValueError(f"phase_left_right must be in [0, 2 pi) rad, not {phase}")
        sine = roads.Sine(amplitude, wavelength)
        out = (_Track(sine), _Track(sine, wavelength * phase / (2.0 * math.pi)))
    elif profile == "iso8608":
        iso_class = road.pop("iso_class", "C")
        gd0 = road.pop("gd0", None)
        if iso_class == "custom" or iso_class == 9:
            if gd0 is None:
                raise ValueError("iso_class 'custom' needs gd0 [m^3]")
        else:
            if gd0 is not None:
                raise ValueError("gd0 is only used with iso_class='custom'")
            gd0 = roads.iso_class_gd0(iso_class)
        band = dict(
            gd0=gd0,
            waviness=road.pop("waviness", 2.0),
            n_min=road.pop("n_min", 0.011),
            n_max=road.pop("n_max", 2.83),
        )
        seed, seed_right = road.pop("seed", 1), road.pop("seed_right", 2)
        left = roads.Iso8608(seed=seed, **band)
        right = left if seed_right == seed else roads.Iso8608(seed=seed_right, **band)
        out = (_Track(left), _Track(right))
    elif profile == "bump":
        bump = roads.Bump(
            road.pop("height", 0.1),
            road.pop("length", 0.5),
            road.pop("position", 5.0),
            road.pop("shape", "halfSine"),
        )
        sides = road.pop("sides", "both")
        on = {"both": (True, True), 1: (True, True), "left": (True, False), 2: (True, False)}
        on.update({"right": (False, True), 3: (False, True)})
        if sides not in on:
            raise ValueError(f"bump sides must be 'both', 'left' or 'right' (1, 2, 3), not {sides!r}")
        out = tuple(_Track(bump if side else None) for side in on[sides])
    elif profile == "external":
        inputs = road.pop("inputs", None)
        if inputs is None or len(inputs) != 8 or not all(callable(f) for f in inputs):
            raise ValueError(
                "profile 'external' needs inputs: 8 callables of t, the height [m] and its rate [m/s] "
                "under frontLeft, frontRight, rearLeft, rearRight in turn"
            )
        out = ("external", tuple(inputs))
    else:
        raise ValueError(f"road profile must be 'sine', 'iso8608', 'bump' or 'external', not {profile!r}")
    if road:
        raise KeyError(f"unknown road parameter(s) for profile {profile!r}: {sorted(road)}")
    return out


# --------------------------------------------------------------------------
# The model
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class _Setup:
    """Everything that is constant over one simulation."""

    par: dict
    mre: bool
    n_pad: float
    speed: float
    tracks: tuple  # per tyre: (_Track, lag [m]), or None with the external road
    inputs: tuple  # the external road's 8 callables, or None
    static: tuple  # static tyre loads, N
    unilateral: bool
    controlled: bool  # coil currents from the controller or the commands (states)
    mu: tuple  # wheel masses
    kt: tuple
    ct: tuple
    ks: tuple
    cs: tuple
    x: tuple  # wheel and suspension points on the chassis
    y: tuple
    X: tuple  # pad points on the chassis
    Y: tuple
    xi: tuple  # pad points on the battery
    x_b: float  # the bolted battery's CG on the chassis

    @property
    def ndof(self):
        return 10 if self.mre else 7


def _make_setup(speed, mount, n_pad, road, vehicle, tyre_contact, controlled):
    if mount not in ("mre", "bolted"):
        raise ValueError(f"mount must be 'mre' or 'bolted', not {mount!r}")
    if tyre_contact not in rm.TYRE_CONTACTS:
        raise ValueError(f"tyre_contact must be 'linear' or 'unilateral', not {tyre_contact!r}")
    speed = float(speed)
    if not speed >= 0.0 or not math.isfinite(speed):
        raise ValueError("speed must be finite and >= 0 m/s")
    if not n_pad > 0:
        raise ValueError("n_pad must be > 0")
    p = vehicle_params(vehicle)
    left, right = _tracks(road)
    wheelbase = p["vehicle.l_f"] + p["vehicle.l_r"]
    if left == "external":
        tracks, inputs = None, right
    else:
        tracks = ((left, 0.0), (right, 0.0), (left, wheelbase), (right, wheelbase))
        inputs = None
    front, rear = ("vehicle.front.", "vehicle.rear.")
    per_corner = {
        name: tuple(p[axle + name] for axle in (front, front, rear, rear))
        for name in ("m_u", "k_t", "c_t", "k_s", "c_s")
    }
    tf, tr, yp = p["vehicle.t_f"] / 2.0, p["vehicle.t_r"] / 2.0, p["vehicle.y_p"]
    return _Setup(
        par=p,
        mre=(mount == "mre"),
        n_pad=float(n_pad),
        speed=speed,
        tracks=tracks,
        inputs=inputs,
        static=static_loads(p, mount),
        unilateral=(tyre_contact == "unilateral"),
        controlled=controlled,
        mu=per_corner["m_u"],
        kt=per_corner["k_t"],
        ct=per_corner["c_t"],
        ks=per_corner["k_s"],
        cs=per_corner["c_s"],
        x=(p["vehicle.l_f"], p["vehicle.l_f"], -p["vehicle.l_r"], -p["vehicle.l_r"]),
        y=(tf, -tf, tr, -tr),
        X=(-p["vehicle.r_f"], -p["vehicle.r_f"], -p["vehicle.r_r"], -p["vehicle.r_r"]),
        Y=(yp, -yp, yp, -yp),
        xi=(p["vehicle.r_1"], p["vehicle.r_1"], -p["vehicle.r_2"], -p["vehicle.r_2"]),
        x_b=-(p["vehicle.r_f"] + p["vehicle.r_r"]) / 2.0,
    )


def _kinks(s):
    """Times [s] > 0 at which a tyre reaches a breakpoint of its track (its entry onto the sine or
    the ISO road, a bump's ends): (track, lag) -> breakpoint b is reached at (b + shift + lag)/v."""
    if s.tracks is None or s.speed == 0.0:
        return set()
    out = set()
    for track, lag in s.tracks:
        if track.profile is not None:
            out.update((b + track.shift + lag) / s.speed for b in track.profile.breakpoints)
    return {t for t in out if t > 0.0}


def _pieces(s, a):
    """The piece of its track each tyre is on from time a on (the breakpoints it has passed),
    decided with the very floats of _kinks()."""
    if s.tracks is None:
        return None
    out = []
    for track, lag in s.tracks:
        if track.profile is None:
            out.append(0)
            continue
        out.append(
            sum(
                1
                for b in track.profile.breakpoints
                if b + track.shift + lag <= 0.0 or (s.speed > 0.0 and (b + track.shift + lag) / s.speed <= a)
            )
        )
    return tuple(out)


def _road(t, s, seg, xp):
    """Heights and rates [(z_r, z_r') per tyre] at t (a float or an array)."""
    if s.inputs is not None:
        if xp is math:
            return [(float(s.inputs[2 * j](t)), float(s.inputs[2 * j + 1](t))) for j in range(4)]
        return [
            (np.array([s.inputs[2 * j](ti) for ti in t]), np.array([s.inputs[2 * j + 1](ti) for ti in t]))
            for j in range(4)
        ]
    out = []
    for (track, lag), piece in zip(s.tracks, seg["pieces"]):
        if track.profile is None:
            out.append((0.0 * t, 0.0 * t))
            continue
        z, slope = track.profile.height(s.speed * t - lag - track.shift, piece)
        out.append((z, s.speed * slope))
    return out


def _evaluate(t, y, s, seg, xp):
    """Forces, accelerations and powers at time(s) t for state(s) y: plain floats (xp = math,
    inside the right-hand side) or one column per time (xp = numpy, the outputs), so that what is
    integrated and what is reported come from the same equations. seg["mre"] holds the four pads'
    MRE coefficients (dicts of floats or of arrays)."""
    n = s.ndof
    zu, vu = [y[j] for j in range(4)], [y[n + j] for j in range(4)]
    zs, ths, phs = y[4], y[5], y[6]
    vs, ws, ps = y[n + 4], y[n + 5], y[n + 6]
    road = _road(t, s, seg, xp)
    floor = max if xp is math else np.maximum

    Ft, g, Fs, dt, dtd, ds, dsd = [], [], [], [], [], [], []
    for j in range(4):
        zr, vr = road[j]
        dt.append(zr - zu[j])
        dtd.append(vr - vu[j])
        f = s.kt[j] * dt[j] + s.ct[j] * dtd[j]
        g.append(s.static[j] + f)  # the contact indicator: static load plus the linear force
        Ft.append(floor(f, -s.static[j]) if s.unilateral else f)
        # Suspension: wheel minus its chassis point.
        ds.append(zu[j] - (zs - s.x[j] * ths + s.y[j] * phs))
        dsd.append(vu[j] - (vs - s.x[j] * ws + s.y[j] * ps))
        Fs.append(s.ks[j] * ds[j] + s.cs[j] * dsd[j])
    p = s.par
    acc = [(Ft[j] - Fs[j]) / s.mu[j] for j in range(4)]
    fz = Fs[0] + Fs[1] + Fs[2] + Fs[3]
    fth = -s.x[0] * Fs[0] - s.x[1] * Fs[1] - s.x[2] * Fs[2] - s.x[3] * Fs[3]
    fph = s.y[0] * Fs[0] + s.y[1] * Fs[1] + s.y[2] * Fs[2] + s.y[3] * Fs[3]
    out = {"road": road, "Ft": Ft, "g": g, "Fs": Fs, "dt": dt, "dtd": dtd, "ds": ds, "dsd": dsd}
    if s.mre:
        zb, thb, phb = y[7], y[8], y[9]
        vb, wb, pb = y[n + 7], y[n + 8], y[n + 9]
        sinh = rm.math_sinh if xp is math else np.sinh
        d, dd, F = [], [], []
        for k in range(4):
            d.append((zs - s.X[k] * ths + s.Y[k] * phs) - (zb - s.xi[k] * thb + s.Y[k] * phb))
            dd.append((vs - s.X[k] * ws + s.Y[k] * ps) - (vb - s.xi[k] * wb + s.Y[k] * pb))
            F.append(s.n_pad * rm.mre_pad_force(d[k], dd[k], seg["mre"][k], sinh))
        Fz = F[0] + F[1] + F[2] + F[3]
        as_ = (fz - Fz) / p["vehicle.m_s"]
        als = (fth + s.X[0] * F[0] + s.X[1] * F[1] + s.X[2] * F[2] + s.X[3] * F[3]) / p["vehicle.I_s"]
        aps = (fph - s.Y[0] * F[0] - s.Y[1] * F[1] - s.Y[2] * F[2] - s.Y[3] * F[3]) / p["vehicle.I_sx"]
        ab = Fz / p["vehicle.m_b"]
        alb = (-s.xi[0] * F[0] - s.xi[1] * F[1] - s.xi[2] * F[2] - s.xi[3] * F[3]) / p["vehicle.I_b"]
        apb = (s.Y[0] * F[0] + s.Y[1] * F[1] + s.Y[2] * F[2] + s.Y[3] * F[3]) / p["vehicle.I_bx"]
        power = s.n_pad * sum(seg["mre"][k]["c0"] * dd[k] * dd[k] for k in range(4))
        acc += [as_, als, aps, ab, alb, apb]
    else:
        # One rigid body (docs/full-car.md "Bolted pack"): heave and pitch coupled by the battery
        # behind the chassis CG (Cramer's rule, floats and arrays alike), roll on its own.
        xb = s.x_b
        mzz = p["vehicle.m_s"] + p["vehicle.m_b"]
        mzt = -p["vehicle.m_b"] * xb
        mtt = p["vehicle.I_s"] + p["vehicle.I_b"] + p["vehicle.m_b"] * xb * xb
        det = mzz * mtt - mzt * mzt
        as_ = (mtt * fz - mzt * fth) / det
        als = (mzz * fth - mzt * fz) / det
        aps = fph / (p["vehicle.I_sx"] + p["vehicle.I_bx"])
        ab, alb, apb = as_ - xb * als, als, aps
        # Bolt reactions: the half car's front and rear mount forces, each split equally between
        # the left and right bolt, plus the roll moment's +-m_phi / (4 y_p): the minimum-norm sharing.
        r1, r2 = p["vehicle.r_1"], p["vehicle.r_2"]
        f_z, m_th, m_ph = p["vehicle.m_b"] * ab, p["vehicle.I_b"] * alb, p["vehicle.I_bx"] * apb
        front = (r2 * f_z - m_th) / (r1 + r2)
        rear = (r1 * f_z + m_th) / (r1 + r2)
        roll = m_ph / (4.0 * p["vehicle.y_p"])
        F = [0.5 * front + roll, 0.5 * front - roll, 0.5 * rear + roll, 0.5 * rear - roll]
        zero = 0.0 * t
        d, dd, power = [zero] * 4, [zero] * 4, zero
        acc += [as_, als, aps]
    out.update(F=F, d=d, dd=dd, power=power, acc=acc, chassis=(as_, als, aps), battery=(ab, alb, apb))
    return out


# Where the controller's states are in the state vector (MRE pads only).
_N_MRE = 21  # 20 mechanical + E_pads
_I_RHO, _I_G, _I_CUR = 21, 22, 26
_N_CONTROLLED = 30


def _controller(t, y, ev, s, c, commands, xp):
    """S, U, F_c and the four coil commands at t (floats or arrays), from the battery's heave and
    pitch (roll is not controlled) and each pad's force: I_p^c = I_max H((F_c - 4 F_p) F_p)."""
    n = s.ndof
    S, U, Fc, phi = cr.sliding_mode_demand(
        y[7], y[8], y[n + 7], y[n + 8], y[_I_RHO], [y[_I_G + i] for i in range(4)], c, xp
    )
    if commands is not None:
        if xp is math:
            cmd = [f(t) for f in commands]
        else:
            cmd = [np.array([f(ti) for ti in t]) for f in commands]
    elif xp is math:
        cmd = [cr.on_off_command((Fc - 4.0 * F) * F, c["epsilonH"]) for F in ev["F"]]
    else:
        cmd = [I_MAX * cr.heaviside((Fc - 4.0 * F) * F, c["epsilonH"]) for F in ev["F"]]
    return S, U, Fc, phi, cmd


def _rhs_factory(s, segment, c, rule, commands, audit):
    n = s.ndof

    def rhs(t, y):
        yl = y.tolist()  # plain floats: much faster than numpy scalars here
        # With the controller each pad's coefficients follow its own coil current.
        seg = dict(segment, mre=[rule(yl[_I_CUR + k]) for k in range(4)]) if s.controlled else segment
        ev = _evaluate(t, yl, s, seg, math)
        d = yl[n : 2 * n] + ev["acc"]
        if s.mre:
            d.append(ev["power"])
        if s.controlled:
            S, U, _Fc, phi, cmd = _controller(t, yl, ev, s, c, commands, math)
            rho_dot, g_dot = cr.adaptation_rates(S, U, yl[_I_RHO], yl[_I_G : _I_G + 4], phi, c)
            tau = c["coilTimeConstant"]
            d += [rho_dot] + g_dot + [(cmd[k] - yl[_I_CUR + k]) / tau for k in range(4)]
        if audit:
            road = ev["road"]
            d.append(sum(ev["Ft"][j] * road[j][1] for j in range(4)))
            d.append(sum(s.ct[j] * ev["dtd"][j] ** 2 for j in range(4)))
            d.append(sum(s.cs[j] * ev["dsd"][j] ** 2 for j in range(4)))
        return d

    return rhs


def _contact_events(s, seg, on_road, rule):
    """solve_ivp's terminal events: each tyre's contact indicator, watched falling while the tyre
    is on the road and rising while it is off (the unilateral tyre's kink)."""

    def indicator(j):
        def g(t, y):
            yl = y.tolist()
            sg = dict(seg, mre=[rule(yl[_I_CUR + k]) for k in range(4)]) if s.controlled else seg
            return _evaluate(t, yl, s, sg, math)["g"][j]

        g.terminal = True
        g.direction = -1.0 if on_road[j] else 1.0
        return g

    return [indicator(j) for j in range(4)]


def output_keys(mount="mre", mode="passive"):
    """The outputs simulate() returns for this mount and control mode (FMU names)."""
    keys = ["time"]
    for body in ("battery", "chassis"):
        keys += [f"{body}.{name}" for name in ("z", "v", "a", "theta", "omega", "alpha")]
        keys += [f"{body}.{name}" for name in ("phi", "rollRate", "rollAcceleration")]
    for c in CORNERS:
        keys += [f"wheel.{c}.z", f"wheel.{c}.v", f"wheel.{c}.a"]
        keys += [f"road.{c}.height", f"road.{c}.heightRate", f"tyre.{c}.contactIndicator"]
        keys += [f"mount.{c}.{name}" for name in ("deflection", "deflectionRate", "force", "current")]
    keys += ["mount.power", "mount.energy"]
    if mount == "mre" and mode != "passive":
        keys += ["control.surface", "control.forceDemand", "control.rhoHat"]
        keys += [f"control.gHat[{i}]" for i in range(1, 5)]
        for c in CORNERS:
            keys += [f"control.{c}.currentCommand", f"control.{c}.coilCurrent"]
    return tuple(keys)


def simulate(
    t_eval,
    speed=20 / 3.6,
    mount="mre",
    mode="passive",
    current=2.0,
    command=None,
    control=None,
    parameter_set="optimized",
    road=None,
    vehicle=None,
    n_pad=1,
    tyre_contact="linear",
    rtol=1e-11,
    atol=1e-13,
    audit=False,
):
    """Time response of the full car (docs/full-car.md).

    t_eval [s] (>= 0, any order); speed [m/s]; mount "mre" or "bolted"; mode "passive" (every pad
    at `current` [A], at once), "semiActive" (the half car's controller, docs/full-car.md
    "Controller") or "external" (command: 4 constants [A] or callables of t, clamped to [0, 2] A,
    through the coil lag; pads in CORNERS order); control: dict overriding
    mrbd.controller_reference.CONTROL_DEFAULTS (names without "control."); road: dict with
    "profile" = "sine" (amplitude, wavelength, phase_left_right [rad]), "iso8608" (iso_class
    "A".."H" or 1..8 or "custom" with gd0 [m^3], waviness, n_min, n_max [cycles/m], seed,
    seed_right), "bump" (height, length, position [m], shape "halfSine" | "cosine", sides "both" |
    "left" | "right") or "external" (inputs: 8 callables of t, height and rate per tyre in CORNERS
    order); vehicle: dict overriding VEHICLE_DEFAULTS (FMU names); n_pad: pads per corner
    (mre.nPad); tyre_contact "linear" | "unilateral".

    Returns a dict of numpy arrays over t_eval keyed by output_keys(mount, mode) (SI; forces on the
    battery, positive up; angles positive nose-down and left side up). With audit=True (constant
    currents, linear tyres) also the energy audit [J]: "road_work", "kinetic", "potential",
    "dissipated_tyre", "dissipated_suspension", "dissipated_pads" and "residual".
    """
    if mode not in ("passive", "semiActive", "external"):
        raise ValueError(f"mode must be 'passive', 'semiActive' or 'external', not {mode!r}")
    controlled = mount == "mre" and mode != "passive"
    if mode == "passive" and command is not None:
        raise ValueError("command is only used with mode='external'")
    if audit and (controlled or tyre_contact != "linear"):
        raise ValueError("the energy audit needs constant currents (passive or bolted) and linear tyres")
    s = _make_setup(speed, mount, n_pad, road, vehicle, tyre_contact, controlled)
    c = cr.control_params(control, {"m_b": s.par["vehicle.m_b"]})
    commands = cr.command_functions(mode, command, CORNERS) if controlled else None
    rule = cr.current_rule(parameter_set)
    fixed = rm.mre_params(parameter_set, current)  # validates the set and the current
    t_eval = np.asarray(t_eval, dtype=float)
    if t_eval.ndim != 1 or t_eval.size == 0:
        raise ValueError("t_eval must be a non-empty 1-D array")
    if not np.all(np.isfinite(t_eval)) or t_eval.min() < 0.0:
        raise ValueError("t_eval must be finite and >= 0 s (the run starts at 0)")

    uniq, inverse = np.unique(t_eval, return_inverse=True)
    t_end = float(uniq[-1])
    edges = [0.0] + sorted(b for b in _kinks(s) if 0.0 < b < t_end) + [t_end]
    n = s.ndof
    n_state = (_N_CONTROLLED if controlled else (_N_MRE if s.mre else 2 * n)) + (3 if audit else 0)
    y0 = np.zeros(n_state)
    if controlled:
        y0[_I_RHO] = c["rho0"]
        y0[_I_CUR : _I_CUR + 4] = I_MAX
    y_out = np.zeros((n_state, uniq.size))
    seg_of_point = np.zeros(uniq.size, dtype=int)
    segs = []
    on_road = [True] * 4  # at rest every tyre carries its static load

    for i in range(len(edges) - 1):  # t_end = 0 gives the single empty [0, 0]
        a, b = edges[i], edges[i + 1]
        last = i == len(edges) - 2
        seg = {"pieces": _pieces(s, a), "mre": [fixed] * 4, "current": current}
        segs.append(seg)
        # A point on a boundary belongs to the later segment (right-continuous inputs), except the final time.
        idx = np.nonzero((uniq >= a) & ((uniq <= b) if last else (uniq < b)))[0]
        seg_of_point[idx] = i
        if b <= a:
            y_out[:, idx] = y0[:, None]
            continue
        pts = uniq[idx]
        te = pts if (pts.size and pts[-1] == b) else np.append(pts, b)
        rhs = _rhs_factory(s, seg, c, rule, commands, audit)
        t_from, done = a, 0
        while True:
            events = _contact_events(s, seg, on_road, rule) if s.unilateral else None
            sol = solve_ivp(
                rhs, (t_from, b), y0, method="DOP853", t_eval=te[done:], rtol=rtol, atol=atol, events=events
            )
            if sol.status == -1:
                raise RuntimeError(f"integration failed on [{t_from}, {b}]: {sol.message}")
            # sol.t is a list, not an array, when a contact change comes before any output time.
            reached = np.size(sol.t)
            n_new = min(reached, idx.size - done)
            if n_new:
                y_out[:, idx[done : done + n_new]] = sol.y[:, :n_new]
            done += reached
            if sol.status == 0:
                y0 = sol.y[:, -1].copy()
                break
            # A tyre left the road or touched it again: go on from there, watching it the other way.
            hit = min((j for j in range(4) if sol.t_events[j].size), key=lambda j: sol.t_events[j][0])
            t_from, y0 = float(sol.t_events[hit][0]), sol.y_events[hit][0].copy()
            # With the same road on both sides a left and a right tyre cross together and only the
            # first is reported: the other's kink is where the first one's is, so the steps still
            # stop at it.
            on_road[hit] = not on_road[hit]

    out = {key: np.zeros(uniq.size) for key in output_keys(mount, mode)}
    out["time"] = uniq.copy()
    audit_out = {}
    for i, seg in enumerate(segs):
        cols = np.nonzero(seg_of_point == i)[0]
        if cols.size == 0:
            continue
        values = _outputs(uniq[cols], y_out[:, cols], s, seg, c, rule, commands, current, audit)
        for key, val in values.items():
            if key in out:
                out[key][cols] = val
            else:
                audit_out.setdefault(key, np.zeros(uniq.size))[cols] = val
    out.update(audit_out)
    if audit:
        out["residual"] = (
            out["road_work"]
            - out["kinetic"]
            - out["potential"]
            - out["dissipated_tyre"]
            - out["dissipated_suspension"]
            - out["dissipated_pads"]
        )
    return {key: val[inverse] for key, val in out.items()}


def _outputs(t, y, s, seg, c, rule, commands, current, audit):
    """The outputs at times t (one segment) from the states y (one column per time)."""
    n = s.ndof
    if s.controlled:
        currents = [y[_I_CUR + k] for k in range(4)]
        seg = dict(seg, mre=[rule(i) for i in currents])
    ev = _evaluate(t, y, s, seg, np)
    zero = np.zeros(t.size)
    (as_, als, aps), (ab, alb, apb) = ev["chassis"], ev["battery"]
    if s.mre:
        battery = (y[7], y[n + 7], ab, y[8], y[n + 8], alb, y[9], y[n + 9], apb)
    else:
        xb = s.x_b
        battery = (y[4] - xb * y[5], y[n + 4] - xb * y[n + 5], ab, y[5], y[n + 5], alb, y[6], y[n + 6], apb)
    chassis = (y[4], y[n + 4], as_, y[5], y[n + 5], als, y[6], y[n + 6], aps)
    names = ("z", "v", "a", "theta", "omega", "alpha", "phi", "rollRate", "rollAcceleration")
    out = {f"battery.{k}": v for k, v in zip(names, battery)}
    out.update({f"chassis.{k}": v for k, v in zip(names, chassis)})
    for j, corner in enumerate(CORNERS):
        out[f"wheel.{corner}.z"] = y[j]
        out[f"wheel.{corner}.v"] = y[n + j]
        out[f"wheel.{corner}.a"] = ev["acc"][j]
        out[f"road.{corner}.height"] = ev["road"][j][0] + zero
        out[f"road.{corner}.heightRate"] = ev["road"][j][1] + zero
        out[f"tyre.{corner}.contactIndicator"] = ev["g"][j]
        out[f"mount.{corner}.deflection"] = ev["d"][j] + zero
        out[f"mount.{corner}.deflectionRate"] = ev["dd"][j] + zero
        out[f"mount.{corner}.force"] = ev["F"][j]
    out["mount.power"] = ev["power"] + zero
    out["mount.energy"] = y[2 * n] if s.mre else zero
    if not s.mre:
        for corner in CORNERS:
            out[f"mount.{corner}.current"] = zero
    elif not s.controlled:
        for corner in CORNERS:
            out[f"mount.{corner}.current"] = zero + current
    else:
        S, _U, Fc, _phi, cmd = _controller(t, y, ev, s, c, commands, np)
        out.update({"control.surface": S, "control.forceDemand": Fc, "control.rhoHat": y[_I_RHO]})
        for i in range(4):
            out[f"control.gHat[{i + 1}]"] = y[_I_G + i]
        for k, corner in enumerate(CORNERS):
            out[f"mount.{corner}.current"] = currents[k]
            out[f"control.{corner}.coilCurrent"] = currents[k]
            out[f"control.{corner}.currentCommand"] = cmd[k] + zero
    if audit:
        out.update(_audit(s, y, ev, seg))
    return out


def _audit(s, y, ev, seg):
    """Energy audit of one segment [J]: the integrated road work and dissipations (extra states),
    the kinetic energy body by body and the elastic energy element by element. A pad stores
    k0 d^2/2 + alpha (cosh(beta d) - 1)/beta (docs/mre-mount.md), written with sinh^2 against
    cancellation."""
    n = s.ndof
    p = s.par
    v = y[n : 2 * n]
    kinetic = sum(0.5 * s.mu[j] * v[j] ** 2 for j in range(4))
    kinetic = kinetic + 0.5 * (p["vehicle.m_s"] * v[4] ** 2 + p["vehicle.I_s"] * v[5] ** 2)
    kinetic = kinetic + 0.5 * p["vehicle.I_sx"] * v[6] ** 2
    if s.mre:
        vb, wb, pb = v[7], v[8], v[9]
    else:
        vb, wb, pb = v[4] - s.x_b * v[5], v[5], v[6]
    kinetic = kinetic + 0.5 * (
        p["vehicle.m_b"] * vb**2 + p["vehicle.I_b"] * wb**2 + p["vehicle.I_bx"] * pb**2
    )
    potential = sum(0.5 * s.kt[j] * ev["dt"][j] ** 2 + 0.5 * s.ks[j] * ev["ds"][j] ** 2 for j in range(4))
    if s.mre:
        for k in range(4):
            m, d = seg["mre"][k], ev["d"][k]
            stiffening = (2.0 * m["alpha"] / m["beta"]) * np.sinh(m["beta"] * d / 2.0) ** 2
            potential = potential + s.n_pad * (0.5 * m["k0"] * d**2 + stiffening)
        pads = y[2 * n]
    else:
        pads = np.zeros(y.shape[1])
    extra = y[-3:]
    return {
        "road_work": extra[0],
        "dissipated_tyre": extra[1],
        "dissipated_suspension": extra[2],
        "dissipated_pads": pads,
        "kinetic": kinetic,
        "potential": potential,
    }


#: simulate()'s outputs in passive mode on the MRE pads.
OUTPUT_KEYS = output_keys("mre", "passive")
