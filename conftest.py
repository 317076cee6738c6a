"""Test-suite settings shared by every test folder.

Hypothesis runs without deadlines (no timing assertions in tests: the first example of a test
may compile a net or a numba kernel, and CI machines are loaded) and derandomised, so a CI run
is reproducible; ``HYPOTHESIS_PROFILE=explore`` draws fresh random examples instead. Without
hypothesis installed (no dev extra) the settings are skipped, so ``pytest nets/`` still runs
the YAML net tests.
"""
from __future__ import annotations

import os

try:  # hypothesis comes with the dev extra; `pytest nets/` in a plain install runs without it
    from hypothesis import HealthCheck, settings
except ImportError:  # pragma: no cover - exercised by tests/hardening/test_net_tests.py
    settings = None

if settings is not None:
    settings.register_profile("ci", deadline=None, derandomize=True, database=None,
                              suppress_health_check=[HealthCheck.too_slow])
    settings.register_profile("explore", deadline=None,
                              suppress_health_check=[HealthCheck.too_slow])
    settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
