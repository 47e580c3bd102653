"""Independent reference of the semi-active controller (docs/controller.md)
on the 6-DOF half car of mrbd.reference.

Written from the model's description only, without looking at the FMU sources. The vehicle,
tyre, suspension and mount equations are mrbd.reference's own (_evaluate);
this module adds the controller states and integrates everything with scipy's
DOP853.

State: [q (6), q' (6), E_mount, rho_hat, g_hat (4), I_1, I_2] (+ audit states).
  q = [z_u1, z_u2, z_s, theta_s, z_b, theta_b], I_i = coil current of mount i.
Each mount's MRE coefficients follow its own coil current I_i by the current
rule of docs/mre-mount.md (mrbd.reference.mre_params, which is that rule for one current).

Modes (the FMU's control.mode):
  "semiActive"  I_cmd,i = I_max * H((F_c/2 - F_i) * F_i)   (docs/controller.md)
  "external"    I_cmd,i = the given command, clamped to [0, I_max]
In both, tau_coil * I_i' = I_cmd,i - I_i with I_i(0) = I_max. The passive mode
(current applied at once) is mrbd.reference.simulate itself.

How the description is read where it leaves room (docs/controller.md lists
the same readings) (the FMU should agree; if it does
not, one of these is the reason):
  * F_i is the total force of mount i on the battery (n_pad pads, elastic +
    viscous + sinh), positive up, evaluated with the lagged coil current I_i;
    F_c is the demanded total on the battery, so each mount aims at F_c/2.
  * phi uses the battery's absolute motion (from static equilibrium), not its
    motion relative to the chassis.
  * "rho_hat is kept >= 0.2/m_b" is a projection of the adaptation law: at or
    below the floor a decreasing rho_hat' is set to 0 (the state never goes
    below it); F_c divides by max(rho_hat, floor) to be safe against round-off.
    With the default sigma1 = 1e-7 and the paper's law rho_hat drifts by ~1 % in
    20 s and reaches the floor after about 500 s of the default road.
  * control adaptation 2 (leakage) adds -leakage*(rho_hat - rho_hat(0)) to
    rho_hat' (before the floor's projection) and -leakage*g_hat to g_hat'.
  * At rest (u = 0) the smoothed H is exactly 1/2, so a vehicle at rest has
    I_cmd = I_max/2 and the coils decay from I(0) = 2 A to 1 A: "at rest it
    stays at rest" holds for the motion, not for the currents.
  * m_b in rho_hat(0) = 1/(ratio m_b) and in the floor is vehicle.m_b.
  * Inside the right-hand side the current fed to the MRE rule is clipped to
    [0, I_max] (the exact I_i stays inside; a Runge-Kutta stage may overshoot
    by round-off, and alpha = alpha1 I^p is undefined below 0).

Public API:
    CONTROL_DEFAULTS, RHO_FLOOR_FACTOR, OUTPUT_KEYS
    heaviside(u, epsilon_h), on_off_command(u, epsilon_h)
    control_params(control, par), sliding_mode_demand(...), adaptation_rates(...),
    command_functions(mode, command, names)   (the law's parts, shared with mrbd.full_car_reference)
    simulate(t_eval, speed, mode, command, control, parameter_set, n_pad,
             amplitude, wavelength, vehicle, rtol, atol, audit)
"""

import math

import numpy as np
from scipy.integrate import solve_ivp

from mrbd import reference as rm

I_MAX = rm.I_MAX

#: The defaults of docs/controller.md, keyed like the FMU's control.* parameters.
CONTROL_DEFAULTS = {
    "lambda": 10.0,  # 1/s, lambda_ss
    "k": 10.0,  # 1/s
    "Gamma": 1.0,  # m/s^2
    "boundaryLayer": 0.01,  # m/s, phi_bl
    "sigma1": 1e-7,
    "sigma2": 1.0,
    "initialMassRatio": 1.2,  # rho_hat(0) = 1/(ratio m_b)
    "epsilonH": 1e3,  # N^2
    "coilTimeConstant": 0.01,  # s
    "adaptation": 1.0,  # 1 = the paper's law, 2 = with leakage (the FMU's Enumeration values)
    "leakage": 0.1,  # 1/s, sigma_l of the law with leakage
}
ADAPTATION_PAPER, ADAPTATION_LEAKAGE = 1, 2
RHO_FLOOR_FACTOR = 0.2  # rho_hat >= 0.2/m_b

OUTPUT_KEYS = (
    "time",
    "battery.z",
    "battery.v",
    "battery.a",
    "battery.theta",
    "battery.omega",
    "chassis.z",
    "chassis.v",
    "chassis.a",
    "chassis.theta",
    "chassis.omega",
    "wheel.front.z",
    "wheel.rear.z",
    "road.front.height",
    "road.rear.height",
    "mount.front.deflection",
    "mount.rear.deflection",
    "mount.front.deflectionRate",
    "mount.rear.deflectionRate",
    "mount.front.force",
    "mount.rear.force",
    "mount.front.current",
    "mount.rear.current",
    "mount.power",
    "mount.energy",
    "control.surface",
    "control.forceDemand",
    "control.front.currentCommand",
    "control.rear.currentCommand",
    # Not FMU outputs: the adaptive estimates, for the tests.
    "control.rhoHat",
    "control.gHat[1]",
    "control.gHat[2]",
    "control.gHat[3]",
    "control.gHat[4]",
)

_N_CORE = 20  # 12 mechanical + E_mount + rho_hat + 4 g_hat + 2 currents
_I_RHO, _I_G, _I_CUR = 13, 14, 18
_AUDIT_KEYS = ("road_work", "dissipated_tyre", "dissipated_suspension", "field_work")


def heaviside(u, epsilon_h):
    """Smoothed Heaviside of docs/controller.md: (1 + tanh(u/epsilon_h))/2 (floats or arrays)."""
    return 0.5 * (1.0 + np.tanh(u / epsilon_h))


def control_params(control, par):
    """The control.* settings (CONTROL_DEFAULTS overridden by `control`, FMU names without
    "control.") with what follows from them and par["m_b"]: rho_floor, rho0 and sigma_l (the
    leakage in force, 0 with the paper's law)."""
    c = rm.with_overrides(CONTROL_DEFAULTS, control, "control")
    c["rho_floor"] = RHO_FLOOR_FACTOR / par["m_b"]
    c["rho0"] = 1.0 / (c["initialMassRatio"] * par["m_b"])
    if c["adaptation"] not in (ADAPTATION_PAPER, ADAPTATION_LEAKAGE):
        raise ValueError(f"control adaptation must be 1 (paper) or 2 (leakage), not {c['adaptation']}")
    # The paper's law has no leakage at all.
    c["sigma_l"] = c["leakage"] if c["adaptation"] == ADAPTATION_LEAKAGE else 0.0
    return c


def current_rule(parameter_set):
    """The current rule (docs/mre-mount.md) as a fast function of the coil current I [A] (float or array).

    Same rule as mrbd.reference.mre_params (the tests check they agree),
    precomputed because the right-hand side needs it twice per evaluation.
    I is clipped to [0, I_max] (see module doc)."""
    p1, p2 = rm.mre_params(parameter_set, 1.0), rm.mre_params(parameter_set, 2.0)
    exponent = math.log2(p2["alpha"] / p1["alpha"])

    def rule(current):
        i = min(max(current, 0.0), I_MAX) if isinstance(current, float) else np.clip(current, 0.0, I_MAX)
        out = {key: p1[key] + (i - 1.0) * (p2[key] - p1[key]) for key in ("k0", "c0", "beta")}
        out["alpha"] = p1["alpha"] * i**exponent
        return out

    return rule


def _mre_current_slope(parameter_set, current):
    """d/dI of k0, c0, alpha, beta at I (for the field work of the energy audit)."""
    p1, p2 = rm.PARAMETER_SETS[parameter_set][1], rm.PARAMETER_SETS[parameter_set][2]
    out = {key: p2[key] - p1[key] for key in ("k0", "c0", "beta")}
    exponent = math.log2(p2["alpha"] / p1["alpha"])
    i = min(max(current, 0.0), I_MAX)
    out["alpha"] = p1["alpha"] * exponent * i ** (exponent - 1.0) if i > 0.0 else 0.0
    return out


def sliding_mode_demand(zb, thb, vb, wb, rho, g, c, xp):
    """Sliding surface S, control law U, total force demand F_c and regressor phi
    (docs/controller.md) from the battery's heave and pitch, rho_hat, g_hat and the settings c of
    control_params(). Floats (xp = math) or arrays (xp = numpy). Returns S, U, F_c, phi."""
    phi = (vb, wb, zb, thb)
    S = vb + c["lambda"] * zb
    U = (
        c["k"] * S
        + g[0] * phi[0]
        + g[1] * phi[1]
        + g[2] * phi[2]
        + g[3] * phi[3]
        + c["lambda"] * vb
        + c["Gamma"] * xp.tanh(S / c["boundaryLayer"])
    )
    Fc = -U / xp.maximum(rho, c["rho_floor"]) if xp is np else -U / max(rho, c["rho_floor"])
    return S, U, Fc, phi


def _law(zb, thb, vb, wb, rho, g, F1, F2, c, xp):
    """Sliding surface, control law and the clipped on-off commands' arguments u_i (docs/controller.md).

    Floats (xp = math) or arrays (xp = numpy). Returns S, U, F_c, (u_1, u_2), phi."""
    S, U, Fc, phi = sliding_mode_demand(zb, thb, vb, wb, rho, g, c, xp)
    return S, U, Fc, ((0.5 * Fc - F1) * F1, (0.5 * Fc - F2) * F2), phi


def on_off_command(u, epsilon_h):
    """The clipped on-off command I_max H(u) [A] on a float u (math.tanh; heaviside() for arrays)."""
    return I_MAX * 0.5 * (1.0 + math.tanh(u / epsilon_h))


def adaptation_rates(S, U, rho, g, phi, c):
    """rho_hat' and the four g_hat' (docs/controller.md, with the leakage sigma_l of c) on floats;
    a decreasing rho_hat' at or below the floor is set to 0 (the projection onto rho_hat >= floor)."""
    rho_dot = -c["sigma1"] * S * U / rho - c["sigma_l"] * (rho - c["rho0"])
    if rho <= c["rho_floor"] and rho_dot < 0.0:
        rho_dot = 0.0  # projection onto rho_hat >= floor
    return rho_dot, [c["sigma2"] * S * x - c["sigma_l"] * gi for x, gi in zip(phi, g)]


def command_functions(mode, command, names=("front", "rear")):
    """One callable t -> clamped external command [A] per name (the mounts, or the full car's
    pads), or None in semiActive mode."""
    if mode == "semiActive":
        if command is not None:
            raise ValueError("command is only used with mode='external'")
        return None
    if mode != "external":
        raise ValueError(f"mode must be 'semiActive' or 'external', not {mode!r}")
    if command is None or len(command) != len(names):
        raise ValueError(
            f"mode='external' needs command=({', '.join(names)}): constants [A] or callables of t"
        )

    def clamp(f):
        return lambda t: min(max(float(f(t) if callable(f) else f), 0.0), I_MAX)

    return tuple(clamp(f) for f in command)


def _rhs_factory(s, seg, c, parameter_set, commands, audit):
    p = s.par
    tau = c["coilTimeConstant"]
    eps = c["epsilonH"]
    rule = current_rule(parameter_set)

    def rhs(t, y):
        yl = y.tolist()
        I1, I2 = yl[_I_CUR], yl[_I_CUR + 1]
        m1, m2 = rule(I1), rule(I2)
        ev = _evaluate(t, yl, s, seg, (m1, m2), math)
        rho, g = yl[_I_RHO], yl[_I_G : _I_G + 4]
        S, U, _Fc, (u1, u2), phi = _law(yl[4], yl[5], yl[10], yl[11], rho, g, ev["F1"], ev["F2"], c, math)
        if commands is None:
            cmd1, cmd2 = on_off_command(u1, eps), on_off_command(u2, eps)
        else:
            cmd1, cmd2 = commands[0](t), commands[1](t)
        rho_dot, g_dot = adaptation_rates(S, U, rho, g, phi, c)
        d = yl[6:12] + list(ev["acc"]) + [ev["P_mount"], rho_dot] + g_dot
        d += [(cmd1 - I1) / tau, (cmd2 - I2) / tau]
        if audit:
            d.append(ev["Ft1"] * ev["vr1"] + ev["Ft2"] * ev["vr2"])
            d.append(p["c_t1"] * ev["dt1d"] ** 2 + p["c_t2"] * ev["dt2d"] ** 2)
            d.append(p["c_s1"] * ev["ds1d"] ** 2 + p["c_s2"] * ev["ds2d"] ** 2)
            d.append(
                _field_power(
                    s, parameter_set, (m1, m2), (I1, I2), (ev["d1"], ev["d2"]), (d[_I_CUR], d[_I_CUR + 1])
                )
            )
        return d

    return rhs


def _evaluate(t, y, s, seg, mre_pair, xp):
    """mrbd.reference's equations with one MRE parameter dict per mount."""
    return rm._evaluate(t, y, s, {"rear_on": seg["rear_on"], "mre": mre_pair}, xp)


def _mount_potential(n_pad, m, d):
    """Elastic energy of one mount [J]: n_pad (k0 d^2/2 + alpha (cosh(beta d) - 1)/beta)."""
    return n_pad * (0.5 * m["k0"] * d**2 + (2.0 * m["alpha"] / m["beta"]) * np.sinh(m["beta"] * d / 2) ** 2)


def _field_power(s, parameter_set, mres, currents, deflections, current_rates):
    """Power the coil current puts into the mounts' elastic energy, sum of dV_i/dI_i I_i' [W]."""
    total = 0.0
    for m, i, d, di in zip(mres, currents, deflections, current_rates):
        dm = _mre_current_slope(parameter_set, i)
        a, b = m["alpha"], m["beta"]
        cosh_m1 = 2.0 * math.sinh(b * d / 2) ** 2
        dV = (
            0.5 * dm["k0"] * d * d
            + dm["alpha"] * cosh_m1 / b
            + a * (d * math.sinh(b * d) / b - cosh_m1 / (b * b)) * dm["beta"]
        )
        total += s.n_pad * dV * di
    return total


def simulate(
    t_eval,
    speed=20 / 3.6,
    mode="semiActive",
    command=None,
    control=None,
    parameter_set="optimized",
    n_pad=2,
    amplitude=0.035,
    wavelength=2.0,
    vehicle=None,
    rtol=1e-10,
    atol=1e-12,
    audit=False,
    method="DOP853",
):
    """Time response with the controller in the loop (MRE mounts only).

    t_eval [s] (>= 0, sorted), speed [m/s], mode "semiActive" or "external",
    command (external only): (front, rear) constants [A] or callables of t [s],
    clamped to [0, 2] A; control: dict overriding CONTROL_DEFAULTS (FMU names
    without "control."). Returns a dict of arrays keyed by OUTPUT_KEYS (SI;
    forces on the battery, positive up). With audit=True it also has the energy
    audit: "road_work", "dissipated_tyre", "dissipated_suspension",
    "field_work" (work of the coil current on the mounts' elastic energy),
    "kinetic", "potential", "residual" = road + field work - kinetic -
    potential - all dissipation [J]. method: scipy's solve_ivp method; "LSODA"
    switches to a stiff method where the paper's adaptation has driven rho_hat
    to its floor and the on-off switching stiffens (8x less CPU than DOP853
    there, measured at 600 s of the default semi-active drive).
    """
    s = rm._make_setup(speed, "mre", n_pad, amplitude, wavelength, vehicle)
    c = control_params(control, s.par)
    commands = command_functions(mode, command)
    t_eval = np.asarray(t_eval, dtype=float)
    if t_eval.ndim != 1 or t_eval.size == 0 or t_eval[0] < 0.0 or np.any(np.diff(t_eval) < 0):
        raise ValueError("t_eval must be a non-empty, sorted 1-D array of times >= 0 s")
    t_end = float(t_eval[-1])
    t_entry = s.wheelbase / s.speed if s.speed > 0.0 else math.inf
    # The rear wheel's entry is a kink in its input: a segment boundary, never inside a step.
    edges = [0.0] + ([t_entry] if 0.0 < t_entry < t_end else []) + [t_end]

    y0 = np.zeros(_N_CORE + (len(_AUDIT_KEYS) if audit else 0))
    y0[_I_RHO] = c["rho0"]
    y0[_I_CUR : _I_CUR + 2] = I_MAX
    y = np.zeros((y0.size, t_eval.size))
    rear_on = np.zeros(t_eval.size, dtype=bool)
    for i in range(len(edges) - 1):
        a, b = edges[i], edges[i + 1]
        last = i == len(edges) - 2
        seg = {"rear_on": a >= t_entry}
        idx = np.nonzero((t_eval >= a) & ((t_eval <= b) if last else (t_eval < b)))[0]
        rear_on[idx] = seg["rear_on"]
        if b <= a:  # t_end = 0
            y[:, idx] = y0[:, None]
            continue
        pts = t_eval[idx]
        te = pts if (pts.size and pts[-1] == b) else np.append(pts, b)
        sol = solve_ivp(
            _rhs_factory(s, seg, c, parameter_set, commands, audit),
            (a, b),
            y0,
            method=method,
            t_eval=te,
            rtol=rtol,
            atol=atol,
        )
        if sol.status != 0:
            raise RuntimeError(f"integration failed on [{a}, {b}]: {sol.message}")
        y[:, idx] = sol.y[:, : idx.size]
        y0 = sol.y[:, -1].copy()
    return _outputs(t_eval, y, rear_on, s, c, parameter_set, commands, audit)


def _outputs(t, y, rear_on, s, c, parameter_set, commands, audit):
    out = {key: np.zeros(t.size) for key in OUTPUT_KEYS}
    out["time"] = t.copy()
    if audit:
        out.update({key: np.zeros(t.size) for key in _AUDIT_KEYS + ("kinetic", "potential")})
    for flag in (False, True):
        cols = np.nonzero(rear_on == flag)[0]
        if cols.size == 0:
            continue
        yc, tc = y[:, cols], t[cols]
        I1, I2 = yc[_I_CUR], yc[_I_CUR + 1]
        rule = current_rule(parameter_set)
        m1, m2 = rule(I1), rule(I2)
        ev = _evaluate(tc, yc, s, {"rear_on": flag}, (m1, m2), np)
        S, _U, Fc, (u1, u2), _phi = _law(
            yc[4], yc[5], yc[10], yc[11], yc[_I_RHO], yc[_I_G : _I_G + 4], ev["F1"], ev["F2"], c, np
        )
        if commands is None:
            cmd1 = I_MAX * heaviside(u1, c["epsilonH"])
            cmd2 = I_MAX * heaviside(u2, c["epsilonH"])
        else:
            cmd1 = np.array([commands[0](ti) for ti in tc])
            cmd2 = np.array([commands[1](ti) for ti in tc])
        values = {
            "battery.z": yc[4],
            "battery.v": yc[10],
            "battery.a": ev["ab"],
            "battery.theta": yc[5],
            "battery.omega": yc[11],
            "chassis.z": yc[2],
            "chassis.v": yc[8],
            "chassis.a": ev["as"],
            "chassis.theta": yc[3],
            "chassis.omega": yc[9],
            "wheel.front.z": yc[0],
            "wheel.rear.z": yc[1],
            "road.front.height": ev["zr1"],
            "road.rear.height": ev["zr2"],
            "mount.front.deflection": ev["d1"],
            "mount.rear.deflection": ev["d2"],
            "mount.front.deflectionRate": ev["d1d"],
            "mount.rear.deflectionRate": ev["d2d"],
            "mount.front.force": ev["F1"],
            "mount.rear.force": ev["F2"],
            "mount.front.current": I1,
            "mount.rear.current": I2,
            "mount.power": ev["P_mount"],
            "mount.energy": yc[12],
            "control.surface": S,
            "control.forceDemand": Fc,
            "control.front.currentCommand": cmd1,
            "control.rear.currentCommand": cmd2,
            "control.rhoHat": yc[_I_RHO],
        }
        for j in range(4):
            values[f"control.gHat[{j + 1}]"] = yc[_I_G + j]
        if audit:
            values.update(_audit(s, yc, ev, (m1, m2)))
        for key, val in values.items():
            out[key][cols] = val
    if audit:
        out["residual"] = (
            out["road_work"]
            + out["field_work"]
            - out["kinetic"]
            - out["potential"]
            - out["dissipated_tyre"]
            - out["dissipated_suspension"]
            - out["mount.energy"]
        )
    return out


def _audit(s, yc, ev, mres):
    p = s.par
    qd = yc[6:12]
    kinetic = 0.5 * (
        p["m_u1"] * qd[0] ** 2
        + p["m_u2"] * qd[1] ** 2
        + p["m_s"] * qd[2] ** 2
        + p["I_s"] * qd[3] ** 2
        + p["m_b"] * qd[4] ** 2
        + p["I_b"] * qd[5] ** 2
    )
    potential = 0.5 * (
        p["k_t1"] * ev["dt1"] ** 2
        + p["k_t2"] * ev["dt2"] ** 2
        + p["k_s1"] * ev["ds1"] ** 2
        + p["k_s2"] * ev["ds2"] ** 2
    )
    potential = (
        potential
        + _mount_potential(s.n_pad, mres[0], ev["d1"])
        + _mount_potential(s.n_pad, mres[1], ev["d2"])
    )
    extra = yc[_N_CORE:]
    out = {key: extra[j] for j, key in enumerate(_AUDIT_KEYS)}
    out.update(kinetic=kinetic, potential=potential)
    return out


if __name__ == "__main__":
    import time

    t = np.arange(20001) * 1e-3
    t0 = time.perf_counter()
    r = simulate(t)
    print(f"semi-active, 20 km/h, 20 s: {time.perf_counter() - t0:.2f} s")
    for key in (
        "battery.a",
        "battery.z",
        "mount.front.force",
        "mount.front.current",
        "control.forceDemand",
        "control.rhoHat",
    ):
        v = r[key]
        print(f"{key:28s} min {v.min():+.6e} max {v.max():+.6e} rms {np.sqrt(np.mean(v * v)):.6e}")
