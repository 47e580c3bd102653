"""mrbd: the Python side of mrbd-fmu (the MRBDHalfCar FMU of a half-car with MRE battery mounts).

Modules:
  reference             the independent reference model (the equations in Python, scipy DOP853)
  controller_reference  the semi-active controller of docs/controller.md, independently
  full_car_reference    the full car of docs/full-car.md (heave, pitch, roll; four pads), independently
  road                  the road profiles (sine, ISO 8608 random, bump, recorded) as the FMU sees them
  fmi_logging           the one process-wide FMI 2 logger callback that every instance shares
  fmu_driver            steps the packaged FMU call by call through fmpy (tests, notebooks)
  stepper               the compiled stepping loop around the FMU's fmi2DoStep / fmi2GetReal
  signal_analysis       Welch PSD, band RMS, hysteresis-loop energy, peaks
  fit_reference         mrbd-fit's independent reference (scipy least squares, pymoo GA)
  sweep                 mrbd-sweep: parameter studies over the FMU on Dask
  paths                 where the checkout, the FMU and the output folders are

Console script: mrbd-sweep. The paper reproduction, the validation report, the benchmarks and
the agreement studies are a separate package built on this one (validation/, mrbd_validation).
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("mrbd")
except PackageNotFoundError:  # imported from a source tree that was never installed
    __version__ = "0+unknown"
