"""Draws the FMU icons packaging/assets/<model>.png, without labels. Each FMU's icon shows its own part in
colour and the rest in grey.

The half-car icons are a side view after the half-car schematic (docs/figures/half_car.svg): the two wheels
on the road, the chassis and the battery pack on its two MRE mounts. MRBDHalfCar has all of it in colour,
MRBDPack the battery on its mounts, HalfCarBody the chassis and wheels.

The full-car icons are a rear view, which shows what the full car adds (roll, left and right): the left and
right wheels on the road, the chassis on the two suspensions and the pack on its left and right pads (the
front ones are hidden behind). MRBDFullCar has all of it in colour, MRBDPack4 the pack on its pads,
FullCarBody the chassis and wheels.

    .venv/bin/python packaging/assets/draw_icons.py

The PNGs are committed source assets (256 x 256 px; FMI 3.0 checkers ask for at least 100 x 100), packed
as model.png (FMI 2.0) and terminalsAndIcons/icon.png (FMI 3.0). PNG metadata carries no date, so a file
only changes when the drawing does.
"""

from pathlib import Path

import matplotlib

matplotlib.use("agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import FancyBboxPatch, Rectangle  # noqa: E402

INK, GREY, BLUE = "#222222", "#b8b8b8", "#1f5fa8"
CHASSIS_FILL, BATTERY_FILL, WHEEL_FILL, PALE = "#e6e6e6", "#ffd970", "#cfcfcf", "#f2f2f2"
# Positions along the car as in the schematic [m]; heights are the drawing's.
L_F, L_R, R_F, R_R = 1.13, 1.12, 0.887, 1.392
X_B = -(R_F + R_R) / 2
ROAD, WHEEL, CHASSIS, BATTERY = 0.0, 0.5, 1.2, 2.0
WHEEL_H, CHASSIS_H, BATTERY_H = 0.26, 0.26, 0.36
PIXELS = 256
# The rear view [drawing units]: the wheels' half track, the pads' lateral positions, the heights.
Y_WHEEL, Y_PAD = 1.4, 0.62
REAR_TYRE, REAR_CHASSIS, REAR_BATTERY = 0.45, 1.5, 2.3
TYRE_W, TYRE_H = 0.42, 0.6


def spring_damper(ax, x, y0, y1, color, lw, gap=0.09):
    """A spring beside a dashpot, from (x, y0) up to (x, y1)."""
    lead = 0.15 * (y1 - y0)
    ax.plot([x - gap, x + gap], [y0, y0], color=color, lw=lw)
    ax.plot([x - gap, x + gap], [y1, y1], color=color, lw=lw)
    ys = np.linspace(y0 + lead, y1 - lead, 7)
    xs = x - gap + 0.6 * gap * np.array([0, 1, -1, 1, -1, 1, 0])
    ax.plot([x - gap, *xs, x - gap], [y0, *ys, y1], color=color, lw=lw, solid_joinstyle="miter")
    mid, h, w = (y0 + y1) / 2, 0.3 * (y1 - y0), 1.1 * gap
    ax.plot([x + gap, x + gap], [y0, mid - h / 2], color=color, lw=lw)
    ax.plot(
        [x + gap - w / 2, x + gap - w / 2, x + gap + w / 2, x + gap + w / 2],
        [mid + h / 2, mid - h / 2, mid - h / 2, mid + h / 2],
        color=color,
        lw=lw,
    )
    ax.plot([x + gap - 0.4 * w, x + gap + 0.4 * w], [mid, mid], color=color, lw=lw * 1.4)
    ax.plot([x + gap, x + gap], [mid, y1], color=color, lw=lw)


def draw(out: Path, vehicle: bool, pack: bool):
    """The schematic with the vehicle (road, wheels, chassis) and/or the pack (battery, mounts) in colour."""
    lw = 1.3
    car_ink, car_fill, wheel_fill = (INK, CHASSIS_FILL, WHEEL_FILL) if vehicle else (GREY, PALE, PALE)
    pack_ink, pack_fill, mount_ink = (INK, BATTERY_FILL, BLUE) if pack else (GREY, PALE, GREY)
    fig = plt.figure(figsize=(1, 1), dpi=PIXELS)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_aspect("equal")
    ax.axis("off")
    xs = np.linspace(-1.95, 1.95, 200)
    road = ROAD + 0.07 * np.sin(2 * np.pi * (xs - 0.3) / 0.9)
    ax.plot(xs, road, color=car_ink, lw=lw)
    for x in (L_F, -L_R):
        y_road = ROAD + 0.07 * np.sin(2 * np.pi * (x - 0.3) / 0.9)
        spring_damper(ax, x, y_road, WHEEL, car_ink, lw * 0.6)
        ax.add_patch(Rectangle((x - 0.22, WHEEL), 0.44, WHEEL_H, fc=wheel_fill, ec=car_ink, lw=lw * 0.7))
        spring_damper(ax, x, WHEEL + WHEEL_H, CHASSIS, car_ink, lw * 0.6)
    ax.add_patch(Rectangle((-1.85, CHASSIS), 3.6, CHASSIS_H, fc=car_fill, ec=car_ink, lw=lw * 0.8))
    top = CHASSIS + CHASSIS_H
    for x in (-R_F, -R_R):
        ax.add_patch(
            FancyBboxPatch(
                (x - 0.14, top + 0.12),
                0.28,
                BATTERY - top - 0.24,
                boxstyle="round,pad=0,rounding_size=0.04",
                fc="#dbe7f6" if pack else PALE,
                ec=mount_ink,
                lw=lw * 0.5,
                zorder=1,
            )
        )
        spring_damper(ax, x, top, BATTERY, mount_ink, lw * 0.6, gap=0.06)
    ax.add_patch(Rectangle((X_B - 0.75, BATTERY), 1.5, BATTERY_H, fc=pack_fill, ec=pack_ink, lw=lw * 0.8))
    # The battery's terminals, so it reads as a battery at icon size.
    for dx in (-0.3, 0.3):
        ax.add_patch(Rectangle((X_B + dx - 0.09, BATTERY + BATTERY_H), 0.18, 0.09, fc=pack_ink, ec=pack_ink))
    ax.set_xlim(-2.0, 2.0)
    ax.set_ylim(-0.75, 3.25)
    fig.savefig(out, format="png", dpi=PIXELS, metadata={"Software": None}, facecolor="white")
    plt.close(fig)


def rear_road(y):
    """The road's height across the lane at lateral position y: level, with a bump under the left wheel."""
    return ROAD + 0.1 * np.exp(-(((y + Y_WHEEL) / 0.32) ** 2))


def draw_rear(out: Path, vehicle: bool, pack: bool):
    """The full car seen from behind with the vehicle (road, wheels, chassis) and/or the pack (battery,
    pads) in colour, in the half-car icons' lines and colours."""
    lw = 1.3
    car_ink, car_fill, wheel_fill = (INK, CHASSIS_FILL, WHEEL_FILL) if vehicle else (GREY, PALE, PALE)
    pack_ink, pack_fill, mount_ink = (INK, BATTERY_FILL, BLUE) if pack else (GREY, PALE, GREY)
    fig = plt.figure(figsize=(1, 1), dpi=PIXELS)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_aspect("equal")
    ax.axis("off")
    ys = np.linspace(-1.95, 1.95, 200)
    ax.plot(ys, rear_road(ys), color=car_ink, lw=lw)
    for y in (-Y_WHEEL, Y_WHEEL):
        spring_damper(ax, y, rear_road(y), REAR_TYRE, car_ink, lw * 0.6)
        # A tyre seen from behind: taller than wide, rounded.
        ax.add_patch(
            FancyBboxPatch(
                (y - TYRE_W / 2, REAR_TYRE),
                TYRE_W,
                TYRE_H,
                boxstyle="round,pad=0,rounding_size=0.08",
                fc=wheel_fill,
                ec=car_ink,
                lw=lw * 0.7,
            )
        )
        spring_damper(ax, y, REAR_TYRE + TYRE_H, REAR_CHASSIS, car_ink, lw * 0.6)
    ax.add_patch(Rectangle((-1.85, REAR_CHASSIS), 3.7, CHASSIS_H, fc=car_fill, ec=car_ink, lw=lw * 0.8))
    top = REAR_CHASSIS + CHASSIS_H
    for y in (-Y_PAD, Y_PAD):
        ax.add_patch(
            FancyBboxPatch(
                (y - 0.14, top + 0.12),
                0.28,
                REAR_BATTERY - top - 0.24,
                boxstyle="round,pad=0,rounding_size=0.04",
                fc="#dbe7f6" if pack else PALE,
                ec=mount_ink,
                lw=lw * 0.5,
                zorder=1,
            )
        )
        spring_damper(ax, y, top, REAR_BATTERY, mount_ink, lw * 0.6, gap=0.06)
    ax.add_patch(Rectangle((-1.0, REAR_BATTERY), 2.0, BATTERY_H, fc=pack_fill, ec=pack_ink, lw=lw * 0.8))
    for dy in (-0.4, 0.4):
        ax.add_patch(Rectangle((dy - 0.09, REAR_BATTERY + BATTERY_H), 0.18, 0.09, fc=pack_ink, ec=pack_ink))
    ax.set_xlim(-2.0, 2.0)
    ax.set_ylim(-0.75, 3.25)
    fig.savefig(out, format="png", dpi=PIXELS, metadata={"Software": None}, facecolor="white")
    plt.close(fig)


def main():
    folder = Path(__file__).parent
    models = (
        ("MRBDHalfCar", draw, True, True),
        ("MRBDPack", draw, False, True),
        ("HalfCarBody", draw, True, False),
        ("MRBDFullCar", draw_rear, True, True),
        ("MRBDPack4", draw_rear, False, True),
        ("FullCarBody", draw_rear, True, False),
    )
    for name, drawing, vehicle, pack in models:
        out = folder / f"{name}.png"
        drawing(out, vehicle, pack)
        print(f"draw_icons: wrote {out} ({out.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
