"""The solids written once (SPEC section 11): ray hits lie on the surface, normals point out,
and the sensor models behave as their specifications say."""
from __future__ import annotations

import numpy as np
import pytest

from cli.sensing.sensors import Camera, Kinect, Stereo, render
from cli.sensing.shapes import Solid, rotation_from_vector

ROT = rotation_from_vector(np.array([0.3, -0.5, 0.8]))
SOLIDS = [Solid("sphere", np.array([0.0, 0.0, 0.04]), np.eye(3), (0.04,)),
          Solid("box", np.array([0.01, 0.0, 0.05]), ROT, (0.05, 0.03, 0.02)),
          Solid("cylinder", np.array([0.0, 0.01, 0.05]), ROT, (0.03, 0.05))]


@pytest.mark.parametrize("solid", SOLIDS, ids=lambda s: s.kind)
def test_ray_hits_lie_on_the_surface_with_outward_normals(solid) -> None:
    cam = Camera.orbit(0.6, 40.0, 20.0, 80, 60, 70.0)
    rays = cam.rays()
    t, n = solid.intersect(cam.position, rays)
    hit = np.isfinite(t)
    assert hit.sum() > 50
    points = cam.position + rays[hit] * t[hit, None]
    assert np.abs(solid.sdf(points)).max() < 1e-9
    # the normal at a seen point faces the camera and equals the sdf's normal
    assert (np.einsum("ij,ij->i", n[hit], rays[hit]) < 0).all()
    assert np.allclose(n[hit], solid.normals(points), atol=1e-6)


def test_depth_is_the_camera_z_at_the_pixel_centre() -> None:
    """No half-pixel offset and a linear depth: a camera looking straight down at the table
    from 0.5 m sees depth 0.5 m in every pixel, and pixel (u, v) back-projects through its
    centre."""
    cam = Camera.looking_at([0.0, 0.0, 0.5], [0.0, 0.0, 0.0], 4, 4, f=4.0)
    away = Solid("sphere", np.array([5.0, 5.0, 0.01]), np.eye(3), (0.01,))
    depth, _, mask = render(away, cam)
    assert np.allclose(depth, 0.5) and not mask.any()
    points = cam.back_project(depth)
    assert np.allclose(points[:, 2], 0.0)
    assert np.allclose(sorted(set(np.round(np.abs(points[:, 0]), 9))), [0.0625, 0.1875])


def test_lowest_point_of_a_tilted_cylinder() -> None:
    lying = Solid("cylinder", np.array([0, 0, 0.03]), rotation_from_vector(np.array([np.pi / 2, 0, 0])), (0.03, 0.08))
    assert lying.lowest_z() == pytest.approx(0.0)


def test_stereo_noise_grows_with_depth_squared() -> None:
    s = Stereo()
    assert s.sigma(1.2, 277.0) == pytest.approx(4 * s.sigma(0.6, 277.0))
    assert s.sigma(0.6, 277.0) == pytest.approx(0.0027, abs=3e-4)  # sensing-facts: ~2.3-2.7 mm


def test_kinect_axial_noise_follows_nguyen() -> None:
    k = Kinect()
    assert k.sigma(0.4) == pytest.approx(np.hypot(0.0012, 0.16 / (580 * 0.075) / 8 / np.sqrt(12)))
    assert k.sigma(2.0) > 3 * k.sigma(0.6)


def test_kinect_range_gate_and_shadow_make_holes() -> None:
    solid = SOLIDS[1]
    rng = np.random.default_rng(0)
    view = Kinect().measure(solid, 160, 120, rng)
    assert np.isnan(view.depth).any() and np.isfinite(view.depth).any()
    blind = Kinect(near=3.0).measure(solid, 160, 120, rng)
    assert np.isnan(blind.depth).all()


def test_stereo_measures_close_to_the_truth_with_a_few_holes() -> None:
    rng = np.random.default_rng(1)
    view = Stereo().measure(SOLIDS[0], 320, 240, rng)
    ok = np.isfinite(view.depth)
    assert 0.5 < ok.mean() < 0.999  # holes: edges, occlusion band, blobs
    err = view.depth[ok] - view.truth_depth[ok]
    assert np.median(np.abs(err)) < 3 * view.sigma
