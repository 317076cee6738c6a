"""Shape fitting (SPEC section 11): synthetic clouds of known shapes and sizes are fitted
within a few millimetres, and the true shape scores highest."""
from __future__ import annotations

import numpy as np
import pytest

from cli.sensing import SensingError
from cli.sensing.clouds import estimate_normals
from cli.sensing.fitting import fit_shapes, relative, reliability, score, tolerance
from cli.sensing.sensors import Camera
from cli.sensing.shapes import Solid, rotation_from_vector

NOISE = 0.001  # 1 mm along each ray


def view_of(solid: Solid, seed: int = 0) -> np.ndarray:
    """The points two cameras above the table see of ``solid``, with 1 mm of depth noise."""
    rng = np.random.default_rng(seed)
    clouds = []
    for az in (0.0, 120.0):
        cam = Camera.orbit(0.6, 45.0, az, 160, 120, 140.0)
        rays = cam.rays()
        t, _ = solid.intersect(cam.position, rays)
        hit = np.isfinite(t)
        t = t[hit] + rng.normal(0, NOISE, hit.sum())
        clouds.append(cam.position + rays[hit] * t[:, None])
    return np.vstack(clouds)


def lying(angle: float) -> np.ndarray:
    """A rotation turning the local z axis horizontal, at ``angle`` around the vertical."""
    return rotation_from_vector(np.array([0, 0, angle])) @ rotation_from_vector(np.array([np.pi / 2, 0, 0]))


CASES = {
    "sphere r=4 cm": Solid("sphere", np.array([0.0, 0.0, 0.04]), np.eye(3), (0.04,)),
    "sphere r=2.5 cm": Solid("sphere", np.array([0.01, -0.01, 0.025]), np.eye(3), (0.025,)),
    "box 10x6x4 cm flat": Solid("box", np.array([0.0, 0.0, 0.02]),
                                rotation_from_vector(np.array([0, 0, 0.4])), (0.05, 0.03, 0.02)),
    "box 8 mm plate": Solid("box", np.array([0.0, 0.0, 0.004]),
                            rotation_from_vector(np.array([0, 0, -0.7])), (0.05, 0.04, 0.004)),
    "cylinder upright": Solid("cylinder", np.array([0.0, 0.0, 0.05]), np.eye(3), (0.03, 0.05)),
    "cylinder lying": Solid("cylinder", np.array([0.0, 0.0, 0.035]), lying(0.6), (0.035, 0.06)),
}


@pytest.mark.parametrize("name", list(CASES))
def test_known_shape_is_recognised_and_sized_within_3_mm(name) -> None:
    solid = CASES[name]
    points = view_of(solid)
    fit = fit_shapes(points, estimate_normals(points), NOISE)
    assert max(fit.scores, key=fit.scores.get) == solid.kind, fit.scores
    model = fit.models[solid.kind]
    # half extents may come out in another order (the box's frame is found, not given)
    assert sorted(model.size) == pytest.approx(sorted(solid.size), abs=0.003)
    assert model.center == pytest.approx(solid.center, abs=0.003)
    assert fit.scores[solid.kind] > 0.8


def test_true_model_scores_near_one_and_wrong_size_lower() -> None:
    solid = CASES["cylinder upright"]
    points = view_of(solid, seed=3)
    normals = estimate_normals(points)
    tol = tolerance(NOISE)
    assert score(solid, points, normals, tol) > 0.85
    fat = Solid("cylinder", solid.center, solid.R, (0.045, 0.05))
    assert score(fat, points, normals, tol) < 0.5


def test_floating_model_is_penalised_by_the_table() -> None:
    solid = CASES["sphere r=4 cm"]
    points = view_of(solid)
    normals = estimate_normals(points)
    raised = Solid("sphere", solid.center + [0, 0, 0.05], solid.R, solid.size)
    assert score(raised, points + [0, 0, 0.05], normals, tolerance(NOISE)) < 0.05
    assert score(raised, points + [0, 0, 0.05], normals, tolerance(NOISE), table_z=None) > 0.85


def test_tolerance_and_reliability_follow_the_noise() -> None:
    assert tolerance(0.0005) == 0.003 and tolerance(0.004) == pytest.approx(0.01)
    assert reliability(2000, 0.001) > 0.99
    assert reliability(2000, 0.0075) < reliability(2000, 0.004) < reliability(2000, 0.002)
    assert reliability(20, 0.001) < reliability(200, 0.001)


def test_holes_lower_the_reliability_and_a_full_view_is_not_discounted() -> None:
    assert reliability(2000, 0.002, fill=0.9) > 0.99
    assert reliability(2000, 0.002, fill=0.3) < 0.05 < reliability(2000, 0.002, fill=0.6)


def test_relative_discounts_leave_the_better_sensor_undiscounted() -> None:
    # the weaker sensor keeps its ratio to the better one; none saw anything: all zero
    assert relative([0.2, 0.8]) == pytest.approx((0.25, 1.0))
    assert relative([0.0, 0.6]) == (0.0, 1.0)
    assert relative([0.0, 0.0]) == (0.0, 0.0)


def test_too_few_points_are_refused() -> None:
    with pytest.raises(SensingError, match="at least 10"):
        fit_shapes(np.zeros((5, 3)), np.zeros((5, 3)), NOISE)
