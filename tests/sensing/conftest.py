"""The sensing tests need the ``sense`` extra (pybullet, scipy), which ``make`` installs."""
import pytest

pytest.importorskip("scipy")
pytest.importorskip("pybullet")
