"""Reading and writing frames and masses: CSV, JSON Lines and Parquet (SPEC sections 7, 12).

- :mod:`cli.io.frames`: frames in (CSV, JSON Lines), one record per physical line, and the
  result rows and writers of ``decide --input`` and ``stream``;
- :mod:`cli.io.masses`: a mass given on the command line (inline JSON, a JSON/YAML file, ``-``).
"""
