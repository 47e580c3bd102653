"""The paper's vehicle scenarios simulated with the FMU (scenarios: the main job); the paper's
printed numbers, once (data); their reproduction with the FMU (runs), as figures (figures) and as
the paper-vs-FMU table (comparison); and the semi-active controller against the passive currents
(control_comparison)."""
