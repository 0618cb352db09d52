"""check, segment, evaluate, shape, read_mesh and write_mesh against the CLI's commands."""

from __future__ import annotations

import json

import numpy as np
import pytest

import sealdec
from conftest import run_cli


def test_shape_is_the_clis_shape(tmp_path, cli):
    run_cli(cli, "shape", "tpipe", "--resolution", 20, "-o", tmp_path / "t.off", "--labels", tmp_path / "t.seg",
            "--regions", tmp_path / "r.seg")
    s = sealdec.shape("tpipe", resolution=20)
    v, f = sealdec.read_mesh(tmp_path / "t.off")
    np.testing.assert_array_equal(s.vertices, v)
    np.testing.assert_array_equal(s.faces, f)
    assert s.labels.tolist() == [int(x) for x in (tmp_path / "t.seg").read_text().split()]
    assert s.over_segment().tolist() == [int(x) for x in (tmp_path / "r.seg").read_text().split()]
    assert len(s.primitives) == len(set(s.labels.tolist())) and s.analytic_volume > 0
    assert sealdec.shape_names() == ["sphere", "box", "dumbbell", "table", "lbracket", "tpipe", "ant", "cup"]
    with pytest.raises(sealdec.InvalidArgumentError, match="sphere"):
        sealdec.shape("teapot")


@pytest.mark.parametrize("extension, ascii", [("off", False), ("obj", False), ("ply", False), ("ply", True),
                                              ("stl", True)])
def test_write_and_read_a_mesh_exactly(tmp_path, dumbbell, extension, ascii):
    path = tmp_path / f"m.{extension}"
    sealdec.write_mesh(path, dumbbell.vertices, dumbbell.faces, ascii=ascii)
    v, f = sealdec.read_mesh(path)
    # STL stores corners, not vertices: they are welded again in order of first appearance.
    np.testing.assert_array_equal(v[f], dumbbell.vertices[dumbbell.faces])
    if extension != "stl":
        np.testing.assert_array_equal(v, dumbbell.vertices)
        np.testing.assert_array_equal(f, dumbbell.faces)
    assert v.dtype == np.float64 and f.dtype == np.uint32 and v.flags.writeable


def test_a_file_of_polygons_warns_and_decompose_file_labels_its_polygons(tmp_path):
    cube = "OFF\n8 6 0\n" + "".join(f"{x} {y} {z}\n" for z in (0, 1) for y in (0, 1) for x in (0, 1))
    cube += "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n"
    (tmp_path / "cube.off").write_text(cube)
    with pytest.warns(sealdec.SealdecWarning, match="split into triangles|polygon"):
        v, f = sealdec.read_mesh(tmp_path / "cube.off")
    assert f.shape == (12, 3)
    with pytest.warns(sealdec.SealdecWarning):
        d = sealdec.decompose_file(tmp_path / "cube.off")
    assert len(d.face_labels) == 6  # one per face of the file, as faces.seg


def test_segment_is_the_clis_segment(tmp_path, cli, dumbbell):
    sealdec.write_mesh(tmp_path / "d.off", dumbbell.vertices, dumbbell.faces)
    printed = run_cli(cli, "segment", tmp_path / "d.off", "--proxies", 12, "--metric", "l2", "-o", tmp_path / "d.seg")
    s = sealdec.segment(dumbbell.vertices, dumbbell.faces, proxies=12, metric="l2")
    assert s.labels.tolist() == [int(x) for x in (tmp_path / "d.seg").read_text().split()]
    assert s.proxies == 12 and f"regions: {s.proxies}" in printed.stdout
    assert f"distortion: {s.distortion:.6g}" in printed.stdout
    with pytest.raises(sealdec.InvalidArgumentError, match="proxies"):
        sealdec.segment(dumbbell.vertices, dumbbell.faces, proxies=0)


def test_evaluate_is_the_clis_eval(tmp_path, cli, dumbbell):
    sealdec.write_mesh(tmp_path / "d.off", dumbbell.vertices, dumbbell.faces)
    candidate = sealdec.segment(dumbbell.vertices, dumbbell.faces, proxies=8).labels
    (tmp_path / "c.seg").write_text("".join(f"{x}\n" for x in candidate))
    (tmp_path / "h.seg").write_text("".join(f"{x}\n" for x in dumbbell.labels))
    printed = run_cli(cli, "eval", tmp_path / "c.seg", "--mesh", tmp_path / "d.off", "--human", tmp_path / "h.seg",
                      "--json")
    expected = json.loads(printed.stdout)
    scores = sealdec.evaluate(candidate, dumbbell.labels, dumbbell.vertices, dumbbell.faces)
    reported = expected.get("mean", expected.get("scores", expected))
    for key in ("rand_index", "gce", "lce", "hamming", "hamming_rm", "hamming_rf", "cut_discrepancy"):
        assert scores[key] == pytest.approx(reported[key], rel=1e-12), key
    assert scores["humans"] == 1
    same = sealdec.evaluate(dumbbell.labels, [dumbbell.labels, dumbbell.labels], dumbbell.vertices, dumbbell.faces)
    assert same["rand_index"] == 0 and same["hamming"] == 0 and same["humans"] == 2


def test_check_passes_a_decomposition_and_its_folder_and_names_a_missing_part(tmp_path, cli, dumbbell):
    d = sealdec.decompose(dumbbell.vertices, dumbbell.faces)
    report = sealdec.check(d, dumbbell.vertices, dumbbell.faces)
    assert report["ok"], report["failures"]
    assert len(report["parts"]) == len(d.parts) and report["volume_sum"]["relative_error"] < 1e-6
    d.write(tmp_path / "out")
    folder = sealdec.check(tmp_path / "out", dumbbell.vertices, dumbbell.faces)
    assert folder["ok"] and folder["files"]["expected_parts"] == len(d.parts)
    sealdec.write_mesh(tmp_path / "d.off", dumbbell.vertices, dumbbell.faces)
    cli_check = json.loads(run_cli(cli, "check", tmp_path / "out", "--input", tmp_path / "d.off", "--json").stdout)
    assert [p["exact_volume"] for p in folder["parts"]] == [p["exact_volume"] for p in cli_check["parts"]]

    (tmp_path / "out" / "part-001.obj").unlink()
    broken = sealdec.check(tmp_path / "out", dumbbell.vertices, dumbbell.faces)
    assert not broken["ok"]
    assert any(line.startswith("part-001.obj: missing") for line in broken["failures"])
    status = run_cli(cli, "check", tmp_path / "out", "--input", tmp_path / "d.off", check=False)
    assert status.returncode == 1


def test_check_uses_the_repaired_surface(dumbbell):
    open_faces = dumbbell.faces[:-1]
    with pytest.warns(sealdec.SealdecWarning):
        d = sealdec.decompose(dumbbell.vertices, open_faces)
    assert sealdec.check(d, dumbbell.vertices, open_faces)["ok"]


def test_tune_allocator_leaves_the_decomposition_as_it_was(dumbbell):
    before = sealdec.decompose(dumbbell.vertices, dumbbell.faces)
    assert sealdec.tune_allocator() is None and "tune_allocator" in sealdec.__all__
    after = sealdec.decompose(dumbbell.vertices, dumbbell.faces)
    assert [p.input_faces.tolist() for p in before.parts] == [p.input_faces.tolist() for p in after.parts]
    assert [p.volume for p in before.parts] == [p.volume for p in after.parts]
