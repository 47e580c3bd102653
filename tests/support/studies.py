"""A small mrbd-sweep study and a writer for study files (tests/test_sweep.py,
test_sweep_runner.py)."""

# 2 speeds x 2 wavelengths x (bolted + MRE at 5 currents) = 24 cases.
STUDY_24 = """
[study]
name = "test24"
stop_time = 2.0
output_interval = 1e-3
metrics_from = 0.5

[fixed]
"mre.parameterSet" = "optimized"

[grid]
speed_kmh = [20, 60]
"road.wavelength" = [0.5, 2.0]

[[variant]]
name = "bolted"
mount = "bolted"

[[variant]]
name = "mre"
mount = "mre"
current = [0.0, 0.5, 1.0, 1.5, 2.0]

[outputs]
keep = ["battery.z"]
keep_interval = 0.05

[[plot]]
kind = "heatmap"
metric = "rms_a"
x = "speed_kmh"
y = "road.wavelength"
facet = "current"
baseline = { variant = "bolted" }

[[plot]]
kind = "pareto"
x = "peak_deflection"
y = "rms_a"
group_by = ["variant", "current"]
aggregate = ["max", "mean"]
"""


def write_study(tmp_path, text, name="study.toml"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p
