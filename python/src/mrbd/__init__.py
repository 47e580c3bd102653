"""mrbd: the Python side of mrbd-fmu (the MRBDHalfCar FMU of a half-car with MRE battery mounts).

Modules:
  reference             the independent reference model (the equations in Python, scipy DOP853)
  controller_reference  the semi-active controller of docs/controller.md, independently
  fmi_logging           the one process-wide FMI 2 logger callback that every instance shares
  fmu_driver            steps the packaged FMU call by call through fmpy (tests, notebooks)
  stepper               the compiled stepping loop around the FMU's fmi2DoStep / fmi2GetReal
  signal_analysis       Welch PSD, band RMS, hysteresis-loop energy, peaks
  paper                 the paper's scenarios (the main job), their reproduction, the controller
  report                the validation report (Markdown and self-contained HTML)
  reference_results     the reference results packaged into the FMU (fmi-ls-ref)
  model_exchange_agreement  Model Exchange against Co-Simulation under fmpy (the README table)
  fit_reference         mrbd-fit's independent reference (scipy least squares, pymoo GA)
  sweep                 mrbd-sweep: parameter studies over the FMU on Dask
  bench                 the benchmark's Python peers and its table
  paths                 where the checkout, the FMU and the output folders are

Console scripts: mrbd-sweep, mrbd-paper-scenarios, mrbd-report, mrbd-reference-results.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("mrbd")
except PackageNotFoundError:  # imported from a source tree that was never installed
    __version__ = "0+unknown"
