"""The fusion study and threshold calibration (SPEC section 11): the bridge from the sensing
front end (:mod:`cli.sensing`) to the pipeline (:mod:`cli.pipeline`).

- :mod:`~cli.study.hypotheses`: fitted shape kinds -> hypothesis ids, in one place;
- :mod:`~cli.study.scenes`: many seeded scenes observed under each sensor condition, on worker
  processes (``--workers``) or a Dask cluster (``--dask``);
- :mod:`~cli.study.methods`: each decision method (one sensor alone, averages, fusion rules,
  fusion + the decision net) scored on those observations;
- :mod:`~cli.study.report`: pictures and the report of a study;
- :mod:`~cli.study.calibrate`: hold, t_A, t_B, t_C learnt from labelled frames.
"""
