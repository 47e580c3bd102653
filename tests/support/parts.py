"""The full car's two parts, MRBDPack4 (the pack on its four pads, driven at its attachment points)
and FullCarBody (the car without its pack, loaded by the pad forces), as the misuse and fuzz suites
address them: the variables that play each role in their cases, the sizes the suites check, and
the inputs that set each part moving (without them the pack stays at rest)."""

import math

CORNERS = ("frontLeft", "frontRight", "rearLeft", "rearRight")
PART_NAMES = ("MRBDPack4", "FullCarBody")

#: Per part: a continuous output that is a state (read by the survivor after each case), a roll
#: output, a continuous input, a Real parameter and a value above its maximum (with the text of
#: the range the FMU names), a fixed Real parameter that must be > 0 (and its default), an Integer
#: parameter and a value below its minimum (and its range), an enumeration and a value that is not
#: one of its items (and the items), the sizes of the variable table, the event indicator vector
#: and the state vector.
ROLES = {
    "MRBDPack4": {
        "output": "battery.z",
        "roll": "battery.phi",
        "input": "attachment.frontLeft.z",
        "above_max": ("current", 3.0, "current = 3 A is outside its range [0, 2] A"),
        "mass": ("vehicle.m_b", 200.0),
        "below_min": ("mre.nPad", 0, "mre.nPad = 0 is outside its range [1, ..]"),
        "not_an_item": ("control.mode", 9, "control.mode = 9 is not one of 1 (passive), 2 (semiActive), 3"),
        "n_variables": 97,
        "n_event_indicators": 0,
        "nx": 16,
    },
    "FullCarBody": {
        "output": "chassis.z",
        "roll": "chassis.phi",
        "input": "pack.frontLeft.force",
        "above_max": (
            "road.phaseLeftRight",
            7.0,
            "road.phaseLeftRight = 7 rad is outside its range [0, 6.283185307179586] rad",
        ),
        "mass": ("vehicle.m_s", 850.0),
        "below_min": ("road.iso.seed", -1, "road.iso.seed = -1 is outside its range [0, 2147483647]"),
        "not_an_item": ("road.profile", 9, "road.profile = 9 is not one of 1 (sine), 2 (iso8608), 3 (bump)"),
        "n_variables": 91,
        "n_event_indicators": 4,
        "nx": 14,
    },
}

#: The pack's drive in the suites: every attachment point heaves 4 mm at 2.8 Hz, the right-hand
#: points a quarter period behind the left-hand ones, so that the battery heaves and rolls. (At 1 cm
#: the pads leave the range their law was identified over at once: 10 mm against 6 mm, 176 mm/s
#: against 151 mm/s; at 4 mm no validity monitor fires in 2 s.)
DRIVE_AMPLITUDE, DRIVE_FREQUENCY = 0.004, 2.8


def drive(t):
    """{input name: value} of the pack's attachment points at time t."""
    w = 2 * math.pi * DRIVE_FREQUENCY
    values = {}
    for corner in CORNERS:
        lag = math.pi / 2 if corner.endswith("Right") else 0.0
        values[f"attachment.{corner}.z"] = DRIVE_AMPLITUDE * math.sin(w * t - lag)
        values[f"attachment.{corner}.v"] = DRIVE_AMPLITUDE * w * math.cos(w * t - lag)
    return values
