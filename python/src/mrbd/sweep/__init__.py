"""mrbd-sweep: parameter studies (grids and Monte-Carlo) over the MRBDHalfCar FMU on Dask.

A study file (TOML, see validation/studies/) lists the parameters to sweep, the
outputs to keep and the metrics; every case is one simulation of the
packaged .fmu on a Dask worker (a LocalCluster by default, or an existing
cluster), and one row per case goes to Parquet. The command line is the
console script mrbd-sweep (``--help``), or python -m mrbd.sweep.

Modules:
  study    reading a study file and expanding it into cases with stable ids
  metrics  the metrics (RMS/peak acceleration, band RMS, peak force, ...)
  worker   one case as an fmpy simulation; the Dask worker plugin that ships the .fmu
  store    Parquet part files, resume, reading results back
  engine   running the cases: serially or on Dask, progress bar, batching
  plots    heatmaps, Pareto fronts, scatter plots from the results
  cli      the mrbd-sweep command line
"""

#: Version of the case-id recipe and of the row layout (part of every case id).
FORMAT_VERSION = "mrbd-sweep/1"
