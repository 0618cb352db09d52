"""sealdec.decompose against `sealdec decompose`: same parts, labels and report; the
options, their defaults and errors the CLI's."""

from __future__ import annotations

import gc
import inspect
import json

import numpy as np
import pytest

import sealdec
from conftest import files_of, report_without_times, run_cli


@pytest.mark.parametrize("name", ["dumbbell", "lbracket"])
def test_arrays_give_the_clis_output_byte_for_byte(tmp_path, cli, name):
    shape = sealdec.shape(name, resolution=24)
    mesh = tmp_path / f"{name}.off"
    run_cli(cli, "shape", name, "--resolution", 24, "-o", mesh)
    run_cli(cli, "decompose", mesh, "-o", tmp_path / "cli", "-q")

    d = sealdec.decompose(shape.vertices, shape.faces)
    d.write(tmp_path / "python")
    cli_files = files_of(tmp_path / "cli")
    assert len(d.parts) >= 2 and "part-001.obj" in cli_files  # the comparison covers cuts
    assert files_of(tmp_path / "python") == cli_files
    assert report_without_times(tmp_path / "python") == report_without_times(tmp_path / "cli")
    # The report property is the report written, but for the seconds.
    written = json.loads((tmp_path / "python" / "report.json").read_text())
    assert {k: v for k, v in d.report.items() if k != "seconds"} == {k: v for k, v in written.items() if k != "seconds"}
    assert d.face_labels.tolist() == [int(x) for x in (tmp_path / "cli" / "faces.seg").read_text().split()]


def test_decompose_file_and_labels_are_the_clis_seg_and_report(tmp_path, cli):
    mesh, seg = tmp_path / "tpipe.off", tmp_path / "tpipe.seg"
    run_cli(cli, "shape", "tpipe", "--resolution", 24, "-o", mesh, "--regions", seg)
    run_cli(cli, "decompose", mesh, "--seg", seg, "--surface-boundary", "regions", "-o", tmp_path / "cli", "-q")
    d = sealdec.decompose_file(mesh, seg=seg, surface_boundary="regions")
    d.write(tmp_path / "file")
    assert files_of(tmp_path / "file") == files_of(tmp_path / "cli")
    cli_report = json.loads((tmp_path / "cli" / "report.json").read_text())
    assert d.report["input"]["path"] == cli_report["input"]["path"] == str(mesh)
    assert report_without_times(tmp_path / "file") == report_without_times(tmp_path / "cli")

    v, f = sealdec.read_mesh(mesh)
    labels = np.array((seg).read_text().split(), dtype=np.int64)
    arrays = sealdec.decompose(v, f, labels=labels, surface_boundary="regions")
    arrays.write(tmp_path / "arrays")
    assert files_of(tmp_path / "arrays") == files_of(tmp_path / "cli")
    assert arrays.report["segmentation"]["kind"] == "array"


def test_the_signature_repeats_the_libraries_defaults():
    defaults = sealdec.default_options()
    for function in (sealdec.decompose, sealdec.decompose_file):
        parameters = inspect.signature(function).parameters
        assert {k: parameters[k].default for k in defaults} == defaults
    # The library's own values, not copies that could drift: lambda 100, quality 2, repair auto.
    assert defaults["lambda_"] == 100 and defaults["tet_quality"] == 2 and defaults["repair"] == "auto"
    assert defaults["max_memory"] is None  # the machine's memory, as the CLI


def test_options_reach_the_library(dumbbell):
    d = sealdec.decompose(dumbbell.vertices, dumbbell.faces, proxies=12, metric="l2", lambda_=50, concavity=0.9,
                          tet_quality=0, no_smooth=True, threads=1)
    o = d.report["options"]
    assert (o["lambda"], o["concavity"], o["tet_quality"], o["smooth"], o["threads"]) == (50, 0.9, 0, False, 1)
    assert d.report["segmentation"]["source"] == "vsa l2, proxies 12"
    assert d.report["stats"]["smooth_iterations"] == 0


def test_the_stopping_rule_and_the_exact_cuts_reach_the_library(dumbbell):
    shipped = sealdec.decompose(dumbbell.vertices, dumbbell.faces)
    assert len(shipped.parts) >= 2
    # No cut scores 10 (the score's bound is about 1.3 times the boundary's concavity).
    whole = sealdec.decompose(dumbbell.vertices, dumbbell.faces, min_score=10.0)
    assert len(whole.parts) == 1 and whole.report["options"]["min_score"] == 10.0
    # The dumbbell's parts are far below the banded cut's size, so the exact cuts change nothing.
    exact = sealdec.decompose(dumbbell.vertices, dumbbell.faces, exact_cuts=True)
    assert [p.input_faces.tolist() for p in exact.parts] == [p.input_faces.tolist() for p in shipped.parts]
    assert not any(c["banded"] for c in exact.report["cuts"])


def test_the_neck_cuts_reach_the_library(dumbbell):
    # One region: no boundary to cut along, so the two parts asked for come from a neck.
    one_region = np.zeros(len(dumbbell.faces), dtype=np.int32)
    d = sealdec.decompose(dumbbell.vertices, dumbbell.faces, labels=one_region, parts=2)
    assert len(d.parts) == 2 and [c["neck"] for c in d.cuts] == [True]
    assert d.report["options"]["neck_saliency"] == sealdec.default_options()["neck_saliency"] == 0.3
    off = sealdec.decompose(dumbbell.vertices, dumbbell.faces, labels=one_region, parts=2, neck_saliency=0)
    assert len(off.parts) == 1 and off.report["options"]["neck_saliency"] == 0



def test_a_double_sided_surface_is_refused_by_default_and_thickened_when_asked():
    box = sealdec.shape("box", resolution=8)
    both_sides = np.vstack([box.faces, box.faces[:, ::-1]])
    with pytest.raises(sealdec.DegenerateFacesError, match="thicken"):
        sealdec.decompose(box.vertices, both_sides)
    with pytest.warns(sealdec.SealdecWarning, match="rebuilt as a shell 0.2 thick"):
        d = sealdec.decompose(box.vertices, both_sides, repair="thicken=0.2")
    assert d.report["repair"]["method"] == "thickened"
    assert sealdec.check(d, box.vertices, both_sides)["ok"]
    # A closed solid is kept as it is.
    kept = sealdec.decompose(box.vertices, box.faces, repair="thicken")
    assert kept.report["repair"]["method"] == "none"

@pytest.mark.parametrize("options, message", [
    ({"metric": "l3"}, "metric must be one of"),
    ({"surface_boundary": "cuts"}, "surface_boundary must be one of"),
    ({"repair": "maybe"}, "repair must be one of"),
    ({"proxies": 0}, "proxies must be a whole number >= 1"),
    ({"proxies": "many"}, "proxies must be a positive whole number or 'auto'"),
    ({"proxies": True}, "proxies must be a whole number"),
    ({"lambda_": -1}, "lambda_ must be a finite number >= 0"),
    ({"lambda_": "big"}, "lambda_ must be a number"),
    ({"concavity": 2.0}, "concavity must lie strictly between 0 and 2"),
    ({"concavity": 0}, "concavity must lie strictly between 0 and 2"),
    ({"convexity": 1.5}, "^convexity must lie in \\[0, 1\\] \\(0 = off\\); got 1.5"),
    ({"convexity": -0.1}, "^convexity must lie in \\[0, 1\\] \\(0 = off\\); got -0.1"),
    ({"convexity": float("nan")}, "^convexity must lie in \\[0, 1\\] \\(0 = off\\); got nan"),
    ({"convexity": "high"}, "convexity must be a number"),
    ({"tet_quality": float("nan")}, "tet_quality must be a finite number >= 0"),
    ({"max_tet_volume": -0.5}, "max_tet_volume must be a finite number >= 0"),
    ({"no_smooth": 1}, "no_smooth must be True or False"),
    ({"exact_cuts": "yes"}, "exact_cuts must be True or False"),
    ({"repair": "thicken=-1"}, "thicken=T' needs a thickness T > 0"),
    ({"repair": "thicken=thin"}, "thicken=T' needs a thickness T > 0"),
    ({"min_score": float("inf")}, "min_score must be a finite number"),
    ({"min_score": "low"}, "min_score must be a number"),
    ({"neck_saliency": 1.0}, "^neck_saliency must lie in \\[0, 1\\) \\(0 = off\\); got 1"),
    ({"neck_saliency": -0.2}, "^neck_saliency must lie in \\[0, 1\\) \\(0 = off\\); got -0.2"),
    ({"neck_saliency": "some"}, "neck_saliency must be a number"),
    ({"max_memory": "lots"}, "max_memory must be a size like"),
    ({"max_memory": -1}, "max_memory must be a whole number >= 0"),
    ({"threads": -2}, "threads must be a whole number >= 0"),
    ({"threads": 1.5}, "threads must be a whole number >= 0"),
])
def test_bad_options_are_refused_with_the_option_named(dumbbell, options, message):
    with pytest.raises(sealdec.InvalidArgumentError, match=message) as caught:
        sealdec.decompose(dumbbell.vertices, dumbbell.faces, **options)
    assert isinstance(caught.value, ValueError)
    assert (caught.value.code, caught.value.exit_status) == ("InvalidArgument", 2)


def test_errors_carry_the_clis_code_and_exit_status(tmp_path, cli, dumbbell):
    # An open mesh: repaired by default, refused with repair="never" as the CLI refuses it.
    open_faces = dumbbell.faces[:-1]
    holed = tmp_path / "holed.off"
    sealdec.write_mesh(holed, dumbbell.vertices, open_faces)
    status = run_cli(cli, "decompose", holed, "--repair", "never", "-o", tmp_path / "out", "-q", check=False)
    with pytest.raises(sealdec.OpenMeshError) as caught:
        sealdec.decompose(dumbbell.vertices, open_faces, repair="never")
    assert isinstance(caught.value, (sealdec.MeshError, ValueError))
    assert caught.value.code == "OpenMesh"
    assert caught.value.exit_status == status.returncode == 10
    assert str(caught.value) in status.stderr

    with pytest.warns(sealdec.SealdecWarning, match="repaired locally"):
        repaired = sealdec.decompose(dumbbell.vertices, open_faces)
    assert repaired.repair["method"] == "local"
    assert repaired.surface is not None and len(repaired.face_labels) == len(open_faces)

    with pytest.raises(sealdec.MissingFileError) as missing:
        sealdec.decompose_file(tmp_path / "nothing.off")
    assert isinstance(missing.value, FileNotFoundError) and missing.value.exit_status == 3
    (tmp_path / "bad.off").write_text("OFF\n3 1 0\n0 0 0\n")
    with pytest.raises(sealdec.ParseError, match="bad.off:3: file ends") as parse:
        sealdec.read_mesh(tmp_path / "bad.off")
    assert parse.value.exit_status == run_cli(cli, "info", tmp_path / "bad.off", check=False).returncode == 4


def test_the_memory_limit_is_a_memory_error_before_any_work(dumbbell):
    with pytest.raises(sealdec.ResourceLimitError) as caught:
        sealdec.decompose(dumbbell.vertices, dumbbell.faces, max_memory="1M")
    assert isinstance(caught.value, MemoryError)
    assert (caught.value.code, caught.value.exit_status) == ("ResourceLimit", 22)
    assert "estimated" in str(caught.value)
    sealdec.decompose(dumbbell.vertices, dumbbell.faces, max_memory="none")


def test_parts_are_read_only_views_kept_alive_by_their_base(dumbbell):
    d = sealdec.decompose(dumbbell.vertices, dumbbell.faces)
    part = d.parts[1]
    vertices, faces, labels = part.vertices, part.faces, d.face_labels
    assert vertices.base is d and faces.base is d and labels.base is d
    assert not vertices.flags.writeable and not vertices.flags.owndata
    assert vertices.dtype == np.float64 and faces.dtype == np.uint32 and faces.shape[1] == 3
    # Two views of one part share its memory: no copies.
    assert np.shares_memory(part.vertices, vertices)
    with pytest.raises(ValueError):
        vertices[0, 0] = 1.0
    expected = vertices.copy(), faces.copy()
    del d, part
    gc.collect()
    np.testing.assert_array_equal(vertices, expected[0])
    np.testing.assert_array_equal(faces, expected[1])
    assert faces.max() < len(vertices)


def test_volumes_and_faces_of_the_parts(dumbbell):
    d = sealdec.decompose(dumbbell.vertices, dumbbell.faces)
    total = sum(p.volume for p in d.parts)
    assert total == pytest.approx(d.report["input"]["volume"], rel=1e-9)
    held = np.concatenate([p.input_faces for p in d.parts])
    assert sorted(held.tolist()) == list(range(len(dumbbell.faces)))
    for p in d.parts:
        assert (d.face_labels[p.input_faces] == p.index).all()
        assert p.area > 0 and p.cut_area > 0


def test_write_follows_the_clis_output_folder_rules(tmp_path, dumbbell):
    d = sealdec.decompose(dumbbell.vertices, dumbbell.faces)
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    with pytest.raises(sealdec.WriteFailedError, match="notes.txt") as caught:
        d.write(foreign)
    assert isinstance(caught.value, OSError) and caught.value.exit_status == 5
    with pytest.raises(sealdec.WriteFailedError):
        sealdec.check_output_folder(foreign)
    d.write(foreign, force=True)
    assert (foreign / "notes.txt").read_text() == "keep me" and (foreign / "part-000.obj").exists()
    d.write(tmp_path / "out")
    d.write(tmp_path / "out")  # an earlier output is replaced
    sealdec.check_output_folder(tmp_path / "out")
    with pytest.raises(sealdec.WriteFailedError, match="working folder"):
        sealdec.check_output_folder(".")
