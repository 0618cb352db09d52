"""sealdec.hulls and decompose(convexity=...): the parts' collision hulls (sealdec/hulls.h) and the
cuts made until the parts fill them, against the library's own measure and the CLI's --hulls."""

from __future__ import annotations

import inspect
import json

import numpy as np
import pytest

import sealdec
from sealdec import _core
from conftest import files_of, report_without_times, run_cli

#: Asked of the parts below; the cup's default parts (its open bowl) fall short of it.
TARGET = 0.9


@pytest.fixture(scope="module")
def cup():
    return sealdec.shape("cup", resolution=48)


#: One candidate cut per part: the cup's handle then comes off with a stub and a strip of its
#: wall follows, parts that plane cuts improve. With the default two, the handle is a whole
#: ring, which no single plane cut improves (docs/limits.md).
CANDIDATES = 1


@pytest.fixture(scope="module")
def cup_parts(cup):
    return sealdec.decompose(cup.vertices, cup.faces, candidates=CANDIDATES)


@pytest.fixture(scope="module")
def convex_cup_parts(cup):
    return sealdec.decompose(cup.vertices, cup.faces, convexity=TARGET, candidates=CANDIDATES)


def outside(hull: sealdec.Hull, points: np.ndarray) -> float:
    """How far the farthest of `points` lies outside the plane of any face of `hull` (<= 0: inside).

    A sliver of (all but) collinear corners, which a flat side of many coplanar points can
    leave, has no plane: its normal is rounding noise. Its neighbours' planes bound the hull
    there (the library's criterion, sealdec/hulls.h's inflation).
    """
    corners = hull.vertices[hull.faces.astype(np.int64)]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    longest = np.max([((corners[:, a] - corners[:, b]) ** 2).sum(axis=1) for a, b in ((1, 0), (2, 1), (0, 2))], axis=0)
    lengths = np.linalg.norm(normals, axis=1)
    keep = lengths > 1e-9 * longest
    assert keep.sum() >= 4
    corners, normals = corners[keep], normals[keep] / lengths[keep, None]
    offsets = np.einsum("ij,ij->i", normals, corners[:, 0])
    return float((points @ normals.T - offsets).max())


def enclosed_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    """The signed volume of a closed mesh: positive when its faces are counter-clockwise seen from outside."""
    a, b, c = (vertices[faces[:, k].astype(np.int64)] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6)


@pytest.mark.parametrize("max_vertices", [64, 12, 0])
def test_one_closed_convex_hull_per_part_holding_all_its_vertices(cup_parts, max_vertices):
    hulls = sealdec.hulls(cup_parts, max_vertices=max_vertices)
    parts = cup_parts.parts
    assert len(parts) >= 2 and len(hulls) == len(parts)
    for part, hull in zip(parts, hulls):
        assert hull.part == part.index
        assert hull.vertices.dtype == np.float64 and hull.vertices.shape[1] == 3
        assert hull.faces.dtype == np.uint32 and hull.faces.shape[1] == 3 and hull.faces.max() < len(hull.vertices)
        if max_vertices:
            assert len(hull.vertices) <= max_vertices
        assert outside(hull, part.vertices) <= 1e-9
        # Its own vertices lie on or inside every face's plane: convex.
        assert outside(hull, hull.vertices) <= 1e-9
        assert enclosed_volume(hull.vertices, hull.faces) == pytest.approx(hull.volume, rel=1e-9)
        assert 0 < hull.convexity <= 1
        assert hull.convexity == pytest.approx(part.volume / hull.volume, rel=1e-12)
    if max_vertices == 0:
        assert all(h.exact for h in hulls)
    if max_vertices == 12:
        # The cup's round parts have far more hull vertices: reduced, so larger than the exact hulls.
        exact = sealdec.hulls(cup_parts, max_vertices=0)
        reduced = [i for i, h in enumerate(hulls) if not h.exact]
        assert reduced
        for i in reduced:
            assert len(exact[i].vertices) > 12 and hulls[i].volume > exact[i].volume


def test_convexity_cuts_until_the_parts_fill_their_hulls(cup_parts, convex_cup_parts):
    default = sealdec.hulls(cup_parts, max_vertices=0)
    assert min(h.convexity for h in default) < TARGET  # so the target asks for cuts
    assert cup_parts.below_convexity == () and not any(c["convexity"] for c in cup_parts.cuts)

    d = convex_cup_parts
    assert len(d.parts) > len(cup_parts.parts)
    assert any(c["convexity"] for c in d.cuts)
    hulls = sealdec.hulls(d, max_vertices=0)
    assert len(hulls) == len(d.parts)
    assert isinstance(d.below_convexity, tuple)
    assert d.below_convexity == tuple(h.part for h in hulls if h.convexity < TARGET)
    assert len(d.below_convexity) < len(d.parts)
    # The hulls hug the parts better than those of the default parts.
    assert sum(h.volume for h in hulls) < sum(h.volume for h in default)
    assert d.report["convexity"]["target"] == TARGET
    assert d.report["convexity"]["parts_below"] == [d.report["parts"][p]["name"] for p in d.below_convexity]


def test_hulls_and_convexity_are_the_clis(tmp_path, cli, cup, convex_cup_parts):
    mesh = tmp_path / "cup.off"
    sealdec.write_mesh(mesh, cup.vertices, cup.faces)
    run_cli(cli, "decompose", mesh, "--convexity", TARGET, "--candidates", CANDIDATES, "--hulls", "--hull-vertices",
            24, "-o", tmp_path / "cli", "-q")
    report = json.loads((tmp_path / "cli" / "report.json").read_text())
    d = sealdec.decompose_file(mesh, convexity=TARGET, candidates=CANDIDATES)
    assert d.face_labels.tolist() == convex_cup_parts.face_labels.tolist()
    assert d.face_labels.tolist() == [int(x) for x in (tmp_path / "cli" / "faces.seg").read_text().split()]
    hulls = sealdec.hulls(d, max_vertices=24)
    assert [(h.volume, h.exact, h.convexity, len(h.vertices), len(h.faces)) for h in hulls] == [
        (p["hull"]["volume"], p["hull"]["exact"], p["hull"]["convexity"], p["hull"]["vertices"], p["hull"]["faces"])
        for p in report["parts"]]
    assert [d.report["parts"][p]["name"] for p in d.below_convexity] == report["convexity"]["parts_below"]
    # The folder with the hulls beside the parts, as the CLI writes it.
    d.write(tmp_path / "python", hulls=True, hull_vertices=24)
    assert "hull-000.obj" in files_of(tmp_path / "cli")
    assert files_of(tmp_path / "python") == files_of(tmp_path / "cli")
    written, expected = (report_without_times(tmp_path / f) for f in ("python", "cli"))
    for r in (written, expected):
        r["hulls"].pop("seconds")
    assert written == expected


def test_the_hull_limit_defaults_to_the_librarys(tmp_path, cup_parts):
    assert inspect.signature(sealdec.hulls).parameters["max_vertices"].default == _core.HULL_MAX_VERTICES == 64
    cup_parts.write(tmp_path / "out", hulls=True)
    assert json.loads((tmp_path / "out" / "report.json").read_text())["hulls"]["max_vertices"] == 64
    cup_parts.write(tmp_path / "plain")
    assert not any(p.name.startswith("hull") for p in (tmp_path / "plain").iterdir())


@pytest.mark.parametrize("max_vertices", [3, 1, -1, True, 2.5, "64", 2_000_000])
def test_a_bad_hull_limit_is_refused(tmp_path, cup_parts, max_vertices):
    with pytest.raises(sealdec.InvalidArgumentError, match="^max_vertices must be 0 \\(no limit\\)") as caught:
        sealdec.hulls(cup_parts, max_vertices=max_vertices)
    assert isinstance(caught.value, ValueError) and caught.value.exit_status == 2
    with pytest.raises(sealdec.InvalidArgumentError, match="^hull_vertices must be 0 \\(no limit\\)"):
        cup_parts.write(tmp_path / "out", hulls=True, hull_vertices=max_vertices)
    assert not (tmp_path / "out").exists()


def test_hulls_take_a_decomposition_only(cup):
    with pytest.raises(sealdec.InvalidArgumentError, match="Decomposition"):
        sealdec.hulls((cup.vertices, cup.faces))
