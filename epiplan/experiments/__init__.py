"""The paper's experiment and its extensions: sweeps of missions over maps, methods, failure
scenarios, team sizes and communication ranges (:mod:`~epiplan.experiments.grid`), run locally
or on a Dask cluster (:mod:`~epiplan.experiments.runner`), and their summary and figures
(:mod:`~epiplan.experiments.report`). ``epiplan sweep`` is the command line.
"""
