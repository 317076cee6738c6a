"""Point clouds (SPEC section 11): files read, the table removed, the object kept; a file
that is not a cloud, NaNs, too few points or nothing above the table are refused."""
from __future__ import annotations

import numpy as np
import pytest

from cli.sensing import SensingError
from cli.sensing.clouds import object_cloud, read_cloud, table_plane
from cli.sensing.observe import estimate_sigma


def scene_points(seed: int = 0, table_z: float = 0.0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    table = np.c_[rng.uniform(-0.3, 0.3, (3000, 2)), rng.normal(table_z, 0.001, 3000)]
    ball = rng.normal(size=(1500, 3))
    ball = 0.04 * ball / np.linalg.norm(ball, axis=1)[:, None]
    ball = ball[ball[:, 2] > -0.035] + [0.0, 0.0, table_z + 0.04]
    stray = rng.uniform(-0.3, 0.3, (5, 3)) + [0, 0, 0.3]  # outliers far above
    return np.vstack([table, ball, stray])


def test_table_removed_and_object_kept() -> None:
    cloud = object_cloud(scene_points(), sigma=0.001)
    assert cloud.table_checked and cloud.table_z == pytest.approx(0.0, abs=1e-3)
    assert cloud.points[:, 2].min() > 0.002 and cloud.points[:, 2].max() < 0.09
    assert len(cloud.points) > 1000
    radial = cloud.points - [0, 0, 0.04]
    assert np.einsum("ij,ij->i", cloud.normals, radial).mean() > 0  # normals point outwards


def test_measured_table_height_wins_when_it_is_near_the_known_one() -> None:
    cloud = object_cloud(scene_points(table_z=0.01), sigma=0.001, table_z=0.0)
    assert cloud.table_z == pytest.approx(0.01, abs=1e-3)


def test_ransac_ignores_a_plane_far_from_the_known_table() -> None:
    rng = np.random.default_rng(0)
    pts = scene_points()
    assert table_plane(pts, 0.5, 0.002, rng) is None


def test_sigma_is_measured_on_the_table() -> None:
    assert estimate_sigma(scene_points()) == pytest.approx(0.001, rel=0.2)


def test_files_round_trip(tmp_path) -> None:
    pts = scene_points()
    np.save(tmp_path / "c.npy", pts)
    np.savetxt(tmp_path / "c.xyz", pts, header="x y z")
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(pts)}\n"
              "property float x\nproperty float y\nproperty float z\nproperty uchar red\nend_header\n")
    body = np.zeros(len(pts), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("red", "u1")])
    body["x"], body["y"], body["z"] = pts.T
    (tmp_path / "c.ply").write_bytes(header.encode() + body.tobytes())
    ascii_ply = (f"ply\nformat ascii 1.0\nelement vertex {len(pts)}\nproperty double x\n"
                 "property double y\nproperty double z\nend_header\n"
                 + "\n".join(" ".join(map(repr, p)) for p in pts.tolist()) + "\n")
    (tmp_path / "a.ply").write_text(ascii_ply)
    for name in ("c.npy", "c.xyz", "c.ply", "a.ply"):
        assert read_cloud(tmp_path / name) == pytest.approx(pts, abs=1e-6), name


@pytest.mark.parametrize("name, content, message", [
    ("bad.ply", b"hello", "not a PLY file"),
    ("bad.xyz", b"1 2\n", "expected x y z"),
    ("bad.npy", b"not numpy", "not a numeric .npy"),
    ("bad.obj", b"v 1 2 3", "unknown cloud format"),
    ("short.ply", b"ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
                  b"property float y\nproperty float z\nend_header\n\x00\x00", "too short"),
])
def test_a_file_that_is_not_a_cloud_is_refused(tmp_path, name, content, message) -> None:
    (tmp_path / name).write_bytes(content)
    with pytest.raises(SensingError, match=message):
        read_cloud(tmp_path / name)


def test_degenerate_clouds_are_refused(tmp_path) -> None:
    nan = scene_points()
    nan[7, 1] = np.nan
    np.save(tmp_path / "nan.npy", nan)
    with pytest.raises(SensingError, match="point 8 .*not a finite number"):
        read_cloud(tmp_path / "nan.npy")
    np.save(tmp_path / "few.npy", np.ones((4, 3)))
    with pytest.raises(SensingError, match="4 points; expected at least 30"):
        read_cloud(tmp_path / "few.npy")
    flat = scene_points()[:3000]  # the table only
    with pytest.raises(SensingError, match="points above the table"):
        object_cloud(flat, sigma=0.001)
    line = np.c_[np.linspace(0, 0.1, 200), np.zeros(200), np.full(200, 0.05)]
    with pytest.raises(SensingError, match="on a line"):
        object_cloud(line, sigma=0.001)
