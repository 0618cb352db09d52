"""sealdec.distributed on a LocalCluster of two worker processes: the output and batch.json
of `sealdec batch`, a mesh that kills its worker failing alone, the CLI's folder rules."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys

import pytest

import sealdec
from conftest import files_of, report_without_times, run_cli

sd = pytest.importorskip("sealdec.distributed")
distributed = pytest.importorskip("distributed")

SHAPES = {"dumbbell": 24, "lbracket": 24, "tpipe": 20, "box": 16}


@pytest.fixture(scope="module")
def client():
    c = sd.local_client(2)
    yield c
    cluster = c.cluster
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def meshes(tmp_path_factory):
    folder = tmp_path_factory.mktemp("meshes")
    for name, resolution in SHAPES.items():
        s = sealdec.shape(name, resolution=resolution)
        sealdec.write_mesh(folder / f"{name}.off", s.vertices, s.faces)
    (folder / "broken.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\nnot a vertex\n3 0 1 2\n")
    return folder


def without_run_details(summary: dict) -> dict:
    """batch.json without what differs between two runs of one batch: seconds, output paths
    and the kind of workers."""
    summary = json.loads(json.dumps(summary))
    for key in ("seconds", "output", "workers"):
        summary.pop(key)
    for r in summary["results"]:
        r.pop("seconds")
        r.pop("output", None)
    return summary


def test_the_command_gives_what_sealdec_batch_gives(tmp_path, cli, meshes):
    threads = 2 * max(1, len(os.sched_getaffinity(0)) // 2)
    batch = run_cli(cli, "batch", meshes, "-o", tmp_path / "cli", "-q", "--jobs", 2, "--threads", threads,
                    check=False)
    dask = subprocess.run([sys.executable, "-m", "sealdec.distributed", str(meshes), "-o", str(tmp_path / "dask"),
                           "--local", "2"], capture_output=True, text=True)
    assert batch.returncode == dask.returncode == 1, dask.stderr  # one mesh failed
    assert "sealdec: error: " + str(meshes / "broken.off") in dask.stderr
    assert "5 meshes, 4 ok, 1 failed, 0 cancelled" in dask.stdout
    for name in SHAPES:
        assert files_of(tmp_path / "dask" / name) == files_of(tmp_path / "cli" / name), name
        assert report_without_times(tmp_path / "dask" / name) == report_without_times(tmp_path / "cli" / name)
    assert not (tmp_path / "dask" / "broken").exists()
    ours = json.loads((tmp_path / "dask" / "batch.json").read_text())
    theirs = json.loads((tmp_path / "cli" / "batch.json").read_text())
    assert ours["workers"] == "dask" and theirs["workers"] == "processes"
    assert ours["results"][0]["output"] == str(tmp_path / "dask" / "box")
    assert without_run_details(ours) == without_run_details(theirs)
    assert [r["status"] for r in ours["results"]] == ["ok", "failed", "ok", "ok", "ok"]
    broken = ours["results"][1]
    assert (broken["error"], broken["exit_status"]) == ("parse_error", 4)


class KillOnStart(distributed.WorkerPlugin):
    """Ends its worker process, as a crash would, when a mesh whose stem holds `word` starts."""

    name = "sealdec-test-kill"

    def __init__(self, word: str) -> None:
        self.word = word

    def transition(self, key, start, finish, **kwargs):
        if finish == "executing" and self.word in str(key):
            os.kill(os.getpid(), signal.SIGKILL)


def test_a_mesh_that_kills_its_worker_fails_alone_after_one_retry(tmp_path, client, meshes):
    paths = [meshes / "dumbbell.off", meshes / "tpipe.off", meshes / "box.off"]
    doomed = tmp_path / "doomed.off"
    shutil.copy(meshes / "lbracket.off", doomed)
    client.register_worker_plugin(KillOnStart("doomed"))
    try:
        summary = sd.decompose_many(paths[:2] + [doomed] + paths[2:], tmp_path / "out", client)
    finally:
        client.unregister_worker_plugin(KillOnStart.name)
    status = {os.path.basename(r["mesh"]): r for r in summary["results"]}
    assert [status[p.name]["status"] for p in paths] == ["ok", "ok", "ok"]
    dead = status["doomed.off"]
    assert (dead["status"], dead["error"], dead["exit_status"]) == ("failed", "internal", 70)
    assert "the worker process for this mesh died before it was done, on 2 worker(s)" in dead["message"]
    assert (summary["succeeded"], summary["failed"]) == (3, 1)
    assert not (tmp_path / "out" / "doomed").exists()
    assert json.loads((tmp_path / "out" / "batch.json").read_text()) == summary
    for p in paths:
        assert (tmp_path / "out" / p.stem / "faces.seg").exists()


def test_output_folders_follow_the_clis_rules(tmp_path, client, meshes):
    out = tmp_path / "out"
    (out / "box").mkdir(parents=True)
    (out / "box" / "notes.txt").write_text("mine")
    with pytest.raises(sealdec.WriteFailedError, match="notes.txt"):
        sd.decompose_many([meshes / "box.off"], out, client)
    assert not (out / "batch.json").exists()  # refused before any task
    with pytest.raises(sealdec.WriteFailedError, match="input"):
        sd.decompose_many(meshes, meshes, client)  # the output may not hold the input
    summary = sd.decompose_many([meshes / "box.off"], out, client, force=True, no_smooth=True)
    assert summary["succeeded"] == 1 and (out / "box" / "notes.txt").read_text() == "mine"
    # An earlier batch output is replaced as a whole: the folders of meshes no longer in it go.
    sd.decompose_many([meshes / "box.off", meshes / "tpipe.off"], tmp_path / "again", client)
    sd.decompose_many([meshes / "tpipe.off"], tmp_path / "again", client)
    assert sorted(p.name for p in (tmp_path / "again").iterdir()) == ["batch.json", "tpipe"]


def test_bad_options_and_meshes_are_refused_before_any_task(tmp_path, client, meshes):
    with pytest.raises(sealdec.InvalidArgumentError, match="concavity"):
        sd.decompose_many([meshes / "box.off"], tmp_path / "out", client, concavity=3)
    with pytest.raises(sealdec.InvalidArgumentError, match="unknown option"):
        sd.decompose_many([meshes / "box.off"], tmp_path / "out", client, lambdaa=3)
    with pytest.raises(sealdec.InvalidArgumentError, match="share the output folder"):
        sd.decompose_many([meshes / "box.off", tmp_path / "box.obj"], tmp_path / "out", client)
    with pytest.raises(sealdec.InvalidArgumentError, match="not a mesh file"):
        sd.decompose_many([meshes / "box.txt"], tmp_path / "out", client)
    assert not (tmp_path / "out").exists()


def test_the_command_takes_the_part_options(tmp_path, client, meshes):
    from sealdec.distributed.__main__ import main

    out = tmp_path / "out"
    status = main([str(meshes), "-o", str(out), "--scheduler", client.scheduler.address, "--parts", "2",
                   "--min-part", "0.01", "--convexity", "0.5", "--min-score", "0.05", "--candidates", "1",
                   "--neck-saliency", "0.4",
                   "--exact-cuts", "--repair", "thicken=0.05", "-q"])
    assert status == 1  # the broken mesh
    for name in ("dumbbell", "lbracket", "tpipe"):
        report = json.loads((out / name / "report.json").read_text())
        assert len(report["parts"]) == 2, name
        assert report["options"]["parts"] == 2
        assert report["options"]["min_part"] == 0.01
        assert report["options"]["convexity"] == 0.5
        assert report["options"]["min_score"] == 0.05
        assert report["options"]["candidates"] == 1
        assert report["options"]["neck_saliency"] == 0.4


def test_the_local_clusters_workers_keep_freed_memory_for_the_next_cut(client):
    plugins = client.run(lambda dask_worker: sorted(dask_worker.plugins))
    assert len(plugins) == 2 and all("sealdec-tune-allocator" in names for names in plugins.values())
