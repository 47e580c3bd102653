"""mrbd_validation: the study built on the mrbd library (python/), not part of it.

Modules:
  paper                     the paper's numbers (paper.data), its nine scenarios (the main job),
                            their reproduction (runs, figures, comparison) and the controller study
  report                    the validation report (Markdown and self-contained HTML), one function
                            per section
  build                     builds the workspace's Rust tools the study calls (mrbd-linear)
  road_report               ISO 8608 road and bump through the FMU (the report's road section)
  reference_results         the reference results packaged into the FMU (fmi-ls-ref)
  model_exchange_agreement  Model Exchange against Co-Simulation under fmpy (the README table)
  fit_identifiability       the Cramér-Rao bounds of the MRE fit and mrbd-fit's spread
  bench                     the benchmark's Python peers and its table

Console scripts: mrbd-paper-scenarios, mrbd-report, mrbd-reference-results. The library never
imports this package (tests/test_layout.py checks it).
"""
