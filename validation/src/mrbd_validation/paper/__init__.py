"""The paper's vehicle scenarios simulated with the FMU (scenarios: the main job), their
comparison with the paper's tables and figures (reproduction), and the semi-active
controller against the passive currents (control_comparison)."""
