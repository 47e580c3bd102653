"""Draws docs/figures/half_car.svg: the half-car, its battery pack and the two
mounts, with the degrees of freedom, the sign conventions and the lever arms.

    .venv/bin/python docs/figures/draw_half_car.py [--out docs/figures/half_car.svg]

Horizontal positions are to scale (the default geometry of docs/parameters.md);
heights are not. The SVG keeps its text as text (svg.fonttype "none") and no
date, so the file only changes when the drawing does.
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Arc, FancyArrowPatch, FancyBboxPatch, Rectangle  # noqa: E402

# Default geometry [m], x forward from the chassis CG (docs/parameters.md).
L_F, L_R = 1.13, 1.12  # chassis CG to front / rear wheel
R_F, R_R = 0.887, 1.392  # chassis CG back to the front / rear mount
R_1, R_2 = 0.265, 0.265  # battery CG to its front / rear attachment
X_B = -(R_F + R_R) / 2  # where the battery CG is drawn (as when bolted)

# Heights of the drawing (not to scale).
ROAD, WHEEL, CHASSIS, BATTERY = 0.0, 0.6, 1.4, 2.3
WHEEL_H, CHASSIS_H, BATTERY_H = 0.22, 0.22, 0.32
INK, BLUE, RED, GREY = "#222222", "#1f5fa8", "#b3261e", "#888888"
SIGN_FONT = 10.5


def spring(ax, x, y0, y1, width=0.07, turns=5, color=INK):
    """A zig-zag spring from (x, y0) up to (x, y1)."""
    lead = 0.15 * (y1 - y0)
    ys = np.linspace(y0 + lead, y1 - lead, 2 * turns + 1)
    xs = x + width * np.array([0] + [(-1) ** i for i in range(1, 2 * turns)] + [0]) / 2
    ax.plot([x, *xs, x], [y0, *ys, y1], color=color, lw=1.2, solid_joinstyle="miter")


def damper(ax, x, y0, y1, width=0.08, color=INK):
    """A dashpot from (x, y0) up to (x, y1)."""
    mid = (y0 + y1) / 2
    h = 0.22 * (y1 - y0)
    ax.plot([x, x], [y0, mid - h / 2], color=color, lw=1.2)
    ax.plot(
        [x - width / 2, x - width / 2, x + width / 2, x + width / 2],
        [mid + h / 2, mid - h / 2, mid - h / 2, mid + h / 2],
        color=color,
        lw=1.2,
    )
    ax.plot([x - 0.7 * width / 2, x + 0.7 * width / 2], [mid + 0.1 * h, mid + 0.1 * h], color=color, lw=1.6)
    ax.plot([x, x], [mid + 0.1 * h, y1], color=color, lw=1.2)


def spring_damper(ax, x, y0, y1, gap=0.07, color=INK):
    ax.plot([x - gap, x + gap], [y0, y0], color=color, lw=1.2)
    ax.plot([x - gap, x + gap], [y1, y1], color=color, lw=1.2)
    spring(ax, x - gap, y0, y1, color=color)
    damper(ax, x + gap, y0, y1, color=color)


def mre_mount(ax, x, y0, y1, label):
    """An MRE mount: spring, dashpot and the strain-stiffening element in one pad."""
    spring_damper(ax, x, y0, y1, gap=0.075, color=BLUE)
    pad = FancyBboxPatch(
        (x - 0.13, y0 + 0.25 * (y1 - y0)),
        0.26,
        0.5 * (y1 - y0),
        boxstyle="round,pad=0.0,rounding_size=0.03",
        fc="#dbe7f6",
        ec=BLUE,
        lw=0.8,
        alpha=0.45,
        zorder=1,
    )
    ax.add_patch(pad)
    ax.text(x + 0.16, (y0 + y1) / 2, label, color=BLUE, fontsize=SIGN_FONT, va="center", ha="left")


def up_arrow(ax, x, y, label, length=0.26, color=RED, side="right"):
    ax.add_patch(
        FancyArrowPatch((x, y), (x, y + length), arrowstyle="-|>", mutation_scale=9, color=color, lw=1.1)
    )
    dx = 0.03 if side == "right" else -0.03
    ax.text(
        x + dx,
        y + length,
        label,
        color=color,
        fontsize=SIGN_FONT,
        ha="left" if side == "right" else "right",
        va="center",
    )


def nose_down(ax, x, y, label, radius=0.16):
    """Pitch, positive nose-down: with the front on the right, clockwise."""
    ax.add_patch(Arc((x, y), 2 * radius, 2 * radius, theta1=-50, theta2=120, color=RED, lw=1.1))
    end = np.deg2rad(-50)
    tip = (x + radius * np.cos(end), y + radius * np.sin(end))
    tangent = (np.sin(end), -np.cos(end))  # clockwise direction of travel
    ax.add_patch(
        FancyArrowPatch(
            (tip[0] - 0.02 * tangent[0], tip[1] - 0.02 * tangent[1]),
            (tip[0] + 0.01 * tangent[0], tip[1] + 0.01 * tangent[1]),
            arrowstyle="-|>",
            mutation_scale=9,
            color=RED,
            lw=1.1,
        )
    )
    ax.text(
        x + radius * 0.75, y + radius * 1.05, label, color=RED, fontsize=SIGN_FONT, ha="left", va="bottom"
    )


def cg(ax, x, y, r=0.045):
    ax.add_patch(Arc((x, y), 2 * r, 2 * r, color=INK, lw=1.0))
    ax.add_patch(matplotlib.patches.Wedge((x, y), r, 0, 90, color=INK))
    ax.add_patch(matplotlib.patches.Wedge((x, y), r, 180, 270, color=INK))


def dimension(ax, x0, x1, y, label, color=INK, label_above=True):
    ax.add_patch(
        FancyArrowPatch(
            (x0, y), (x1, y), arrowstyle="<|-|>", mutation_scale=8, color=color, lw=0.9, shrinkA=0, shrinkB=0
        )
    )
    ax.text(
        (x0 + x1) / 2,
        y + (0.025 if label_above else -0.03),
        label,
        color=color,
        fontsize=SIGN_FONT,
        ha="center",
        va="bottom" if label_above else "top",
    )


def extension(ax, x, y0, y1):
    ax.plot([x, x], [y0, y1], color=GREY, lw=0.7, ls=(0, (3, 2)))


def draw(out: Path):
    plt.rcParams.update(
        {
            "svg.fonttype": "none",
            "svg.hashsalt": "mrbd-half-car",
            "font.size": SIGN_FONT,
            "mathtext.fontset": "dejavusans",
        }
    )
    fig, ax = plt.subplots(figsize=(10.0, 7.4))
    ax.set_aspect("equal")
    ax.axis("off")

    # Road: the sine seen by both tyres, and the direction of travel.
    xs = np.linspace(-1.95, 1.85, 400)
    ax.plot(xs, ROAD + 0.05 * np.sin(2 * np.pi * (xs - 0.3) / 0.9), color=INK, lw=1.4)
    ax.add_patch(FancyArrowPatch((1.55, -0.62), (2.1, -0.62), arrowstyle="-|>", mutation_scale=11, color=INK))
    ax.text(1.55, -0.68, r"travel, speed $v$", fontsize=SIGN_FONT, va="top")

    for x, i, side in ((L_F, 1, "right"), (-L_R, 2, "left")):
        name = "front" if i == 1 else "rear"
        road_y = ROAD + 0.05 * np.sin(2 * np.pi * (x - 0.3) / 0.9)
        ax.plot([x], [road_y], "o", color=INK, ms=3)
        # Tyre (road to wheel), wheel mass, suspension (wheel to chassis).
        spring_damper(ax, x, road_y, WHEEL)
        ax.text(
            x + (0.17 if side == "right" else -0.17),
            (road_y + WHEEL) / 2,
            rf"$k_{{t{i}}},\ c_{{t{i}}}$",
            fontsize=SIGN_FONT,
            ha="left" if side == "right" else "right",
            va="center",
        )
        ax.add_patch(Rectangle((x - 0.17, WHEEL), 0.34, WHEEL_H, fc="#eeeeee", ec=INK, lw=1.1))
        ax.text(x, WHEEL + WHEEL_H / 2, rf"$m_{{u{i}}}$", ha="center", va="center", fontsize=SIGN_FONT + 0.5)
        spring_damper(ax, x, WHEEL + WHEEL_H, CHASSIS)
        ax.text(
            x + (0.17 if side == "right" else -0.17),
            (WHEEL + WHEEL_H + CHASSIS) / 2,
            rf"$k_{{s{i}}},\ c_{{s{i}}}$",
            fontsize=SIGN_FONT,
            ha="left" if side == "right" else "right",
            va="center",
        )
        off = 0.24 if side == "right" else -0.24
        up_arrow(ax, x + off, WHEEL + 0.02, rf"$z_{{u{i}}}$", side=side)
        up_arrow(ax, x + off, ROAD - 0.36, rf"$z_{{r{i}}}$ ({name} road)", length=0.2, side=side)

    # Chassis with its CG at x = 0.
    ax.add_patch(Rectangle((-1.9, CHASSIS), 3.45, CHASSIS_H, fc="#f3f3f3", ec=INK, lw=1.3))
    cg(ax, 0.0, CHASSIS + CHASSIS_H / 2)
    ax.text(
        0.5, CHASSIS + CHASSIS_H / 2, r"chassis $m_s,\ I_s$", ha="left", va="center", fontsize=SIGN_FONT + 0.5
    )
    up_arrow(ax, 0.34, CHASSIS + CHASSIS_H + 0.02, r"$z_s$", length=0.3)
    nose_down(ax, 0.0, CHASSIS + CHASSIS_H / 2, r"$\theta_s$", radius=0.2)

    # Battery on its two MRE mounts (both behind the chassis CG).
    top = CHASSIS + CHASSIS_H
    for x, _label in ((-R_F, r"$F_1$: front mount"), (-R_R, r"$F_2$: rear mount")):
        mre_mount(ax, x, top, BATTERY, "")
        ax.plot([x], [top], "o", color=BLUE, ms=3)
    ax.text(
        -R_F + 0.16,
        (top + BATTERY) / 2 + 0.09,
        r"$F_1$, $\delta_1$, $I_1$",
        color=BLUE,
        fontsize=SIGN_FONT,
        ha="left",
        va="center",
    )
    ax.text(
        -R_F + 0.16,
        (top + BATTERY) / 2 - 0.09,
        r"MRE, $n_\mathrm{pad}$ pads",
        color=BLUE,
        fontsize=SIGN_FONT - 1,
        ha="left",
        va="center",
    )
    ax.text(
        -R_R - 0.16,
        (top + BATTERY) / 2 + 0.05,
        r"$F_2$, $\delta_2$, $I_2$",
        color=BLUE,
        fontsize=SIGN_FONT,
        ha="right",
        va="center",
    )
    bx0, bx1 = X_B - R_1 - 0.18, X_B + R_2 + 0.18
    ax.add_patch(Rectangle((bx0, BATTERY), bx1 - bx0, BATTERY_H, fc="#fff4d6", ec=INK, lw=1.3))
    cg(ax, X_B, BATTERY + BATTERY_H / 2)
    ax.text(
        bx0 - 0.04,
        BATTERY + BATTERY_H / 2,
        r"battery $m_b,\ I_b$",
        ha="right",
        va="center",
        fontsize=SIGN_FONT + 0.5,
    )
    for x in (X_B + R_1, X_B - R_2):
        ax.plot([x], [BATTERY], "o", color=BLUE, ms=3)
    up_arrow(ax, X_B + 0.42, BATTERY + BATTERY_H + 0.02, r"$z_b$", length=0.26)
    nose_down(ax, X_B, BATTERY + BATTERY_H / 2, r"$\theta_b$", radius=0.13)

    # Lever arms. Battery: from its CG to its attachments.
    y_b = BATTERY + BATTERY_H + 0.42
    for x in (X_B, X_B + R_1, X_B - R_2):
        extension(ax, x, BATTERY, y_b + 0.05)
    dimension(ax, X_B, X_B + R_1, y_b, r"$r_1$", color=BLUE)
    dimension(ax, X_B - R_2, X_B, y_b, r"$r_2$", color=BLUE)
    # Chassis: from its CG back to the mounts.
    y_r = y_b + 0.26
    for x in (0.0, -R_F, -R_R):
        extension(ax, x, top if x else CHASSIS + CHASSIS_H + 0.35, y_r + 0.16 + 0.05)
    dimension(ax, -R_F, 0.0, y_r, r"$r_f$")
    dimension(ax, -R_R, 0.0, y_r + 0.16, r"$r_r$")
    # Chassis: from its CG to the wheels, below the road.
    y_l = ROAD - 0.62
    for x in (0.0, L_F, -L_R):
        extension(ax, x, y_l - 0.05, CHASSIS if x == 0.0 else ROAD - 0.05)
    dimension(ax, 0.0, L_F, y_l, r"$l_f$", label_above=False)
    dimension(ax, -L_R, 0.0, y_l, r"$l_r$", label_above=False)
    ax.text(L_F, y_l - 0.2, r"front: $x = +l_f$", ha="center", fontsize=SIGN_FONT - 0.5, va="top")
    ax.text(-L_R, y_l - 0.2, r"rear: $x = -l_r$", ha="center", fontsize=SIGN_FONT - 0.5, va="top")

    # Sign conventions.
    ox, oy = 0.75, 3.05
    ax.add_patch(FancyArrowPatch((ox, oy), (ox + 0.35, oy), arrowstyle="-|>", mutation_scale=10, color=INK))
    ax.add_patch(FancyArrowPatch((ox, oy), (ox, oy + 0.35), arrowstyle="-|>", mutation_scale=10, color=INK))
    ax.text(ox + 0.38, oy, r"$x$ forward", va="center", fontsize=SIGN_FONT)
    ax.text(ox, oy + 0.38, r"$z$ up", ha="center", va="bottom", fontsize=SIGN_FONT)
    notes = [
        r"$z$ up, pitch $\theta$ positive nose-down (clockwise here)",
        r"$x$ from each body's own CG: a point at $x$ moves $z - x\,\theta$",
        r"mount deflection $\delta_i$ = chassis attachment $-$ battery attachment",
        r"$F_i > 0$ pushes the battery up and the chassis down",
        "horizontal distances to scale, heights not",
    ]
    for k, line in enumerate(notes):
        ax.text(0.45, oy - 0.2 - 0.15 * k, line, fontsize=SIGN_FONT - 0.5, va="top", color=INK)

    ax.set_xlim(-2.5, 2.75)
    ax.set_ylim(ROAD - 0.95, y_r + 0.45)
    fig.tight_layout(pad=0.2)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, format="svg", metadata={"Date": None})
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).with_name("half_car.svg"))
    args = parser.parse_args()
    draw(args.out)
    print(f"draw_half_car: wrote {args.out}")


if __name__ == "__main__":
    main()
