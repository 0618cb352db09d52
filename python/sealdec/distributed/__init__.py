"""``sealdec batch`` on a Dask cluster: one task per mesh, spread over many machines.

:func:`decompose_many` submits one task per mesh to a ``dask.distributed`` client. Each
task reads its mesh, decomposes it and writes its output folder ``OUT/<stem>/`` as a worker
process of ``sealdec batch`` does; the caller then writes ``OUT/batch.json`` with the same
summary as ``sealdec batch``, and returns it. The command-line form is::

    python3 -m sealdec.distributed LIST_OR_DIR -o OUTDIR --scheduler tcp://HOST:8786
    python3 -m sealdec.distributed LIST_OR_DIR -o OUTDIR --local 4

What the workers need: sealdec installed (the same version), and the meshes and OUTDIR at
the same paths as on the calling machine (a shared file system); relative paths are made
absolute on the calling machine first.

A failing mesh is reported with its error, as in ``sealdec batch``, while the others go on.
The meshes are handed out one per task slot of the cluster at a time, largest file first,
so that a worker holds only the meshes it runs. A mesh whose run kills its worker process (a
crash, the OOM killer, the nanny's memory limit) fails alone when every worker runs one
task at a time (``dask worker --nthreads 1``, as ``--local`` starts them): the scheduler
runs it once more on another worker (``distributed.scheduler.allowed-failures``, which
:func:`local_client` sets to 1; start a scheduler of your own with
``DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES=1``, Dask's default being 3), and when that
worker dies too the mesh is reported as failed (``internal``, exit status 70, "the worker
process for this mesh died ...").

Each mesh runs with ``threads`` threads (0: the cores of its worker's machine shared out
among the task slots of the workers there, at least one). The output folders follow the
CLI's rules (sealdec/output_folder.h): OUTDIR and every OUTDIR/<stem> must be new, empty
or an earlier sealdec output, unless ``force``; they are checked before any task is
submitted, and an earlier batch output is replaced as a whole.
"""

from __future__ import annotations

import json
import os
import time
import uuid
from typing import Any, Iterable, Optional, Union

from .. import _core
from .._errors import CancelledError, InvalidArgumentError

try:
    import dask
    import distributed
except ImportError as e:  # pragma: no cover - the message is the point
    raise ImportError("sealdec.distributed needs Dask's distributed scheduler "
                      "(Debian: python3-distributed; pip: distributed)") from e

__all__ = ["decompose_many", "local_client"]

#: How often a running mesh asks whether the batch was cancelled (a call to the scheduler).
CANCEL_POLL_SECONDS = 0.5

_OPTION_NAMES = tuple(_core.default_options())


class _TunedAllocator(distributed.WorkerPlugin):
    """Calls :func:`sealdec.tune_allocator` in each worker process, as it starts (restarted
    ones too)."""

    name = "sealdec-tune-allocator"

    def setup(self, worker: Any) -> None:
        _core.tune_allocator()


def local_client(workers: int) -> distributed.Client:
    """A client of a new LocalCluster of ``workers`` single-threaded worker processes.

    The scheduler runs a task whose worker died once more, then reports it
    (``allowed-failures`` 1). The worker processes exist for sealdec's work alone, so each
    keeps freed memory for the next cut (:func:`sealdec.tune_allocator`), as the workers of
    ``sealdec batch`` do; the workers of a cluster of your own are left as they are. Close
    the client (and its cluster) when done: ``client.close(); client.cluster.close()``, or
    use it as a context manager.
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InvalidArgumentError(f"workers must be a whole number >= 1; got {workers!r}")
    with dask.config.set({"distributed.scheduler.allowed-failures": 1}):
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                           dashboard_address=None)
    client = distributed.Client(cluster, set_as_default=False)
    client.register_worker_plugin(_TunedAllocator(), name=_TunedAllocator.name)
    return client


class _BatchCancel:
    """A task's cancel object: the batch's Dask Event, asked at most every CANCEL_POLL_SECONDS."""

    def __init__(self, name: str) -> None:
        self._event = distributed.Event(name)
        self._asked = 0.0
        self._set = False

    def is_set(self) -> bool:
        now = time.monotonic()
        if not self._set and now - self._asked >= CANCEL_POLL_SECONDS:
            self._asked = now
            self._set = bool(self._event.is_set())
        return self._set


def _outcome(ok: bool, code: str, message: str, seconds: float = 0.0) -> str:
    """A mesh's outcome in the form a worker of `sealdec batch` answers it (batch_run.h)."""
    return json.dumps({"ok": ok, "error": _core.ERROR_CODES[code], "message": message, "out_of_memory": False,
                       "faces": 0, "parts": 0, "seconds": seconds, "warnings": []})


def _threads_here(threads_by_host: dict) -> int:
    worker = distributed.get_worker()
    host = distributed.comm.get_address_host(worker.address)
    if host in threads_by_host:
        return threads_by_host[host]
    return max(1, len(os.sched_getaffinity(0)) // max(1, worker.state.nthreads))


def _run_mesh(mesh: str, out_dir: str, options: dict, force: bool, threads: int, threads_by_host: dict,
              cancel_name: str) -> str:
    """The task of one mesh, on a worker: its outcome as a line of JSON (batch_run.h)."""
    cancel = _BatchCancel(cancel_name)
    if cancel.is_set():
        return _outcome(False, "Cancelled", "the batch was cancelled before this mesh started")
    return _core.run_batch_mesh(mesh, out_dir, options, force, threads or _threads_here(threads_by_host), cancel)


def _cluster_threads(client: distributed.Client, threads: int) -> tuple[int, int, dict]:
    """Task slots (jobs), threads in all, and the threads of a mesh on each host."""
    workers = client.scheduler_info()["workers"]
    if not workers:
        client.wait_for_workers(1, timeout=60)
        workers = client.scheduler_info()["workers"]
    cores = client.run(lambda: len(os.sched_getaffinity(0)))
    slots_by_host: dict[str, int] = {}
    cores_by_host: dict[str, int] = {}
    for address, info in workers.items():
        host = distributed.comm.get_address_host(address)
        slots_by_host[host] = slots_by_host.get(host, 0) + info["nthreads"]
        cores_by_host[host] = cores.get(address, 1)
    each = {h: threads or max(1, cores_by_host[h] // slots_by_host[h]) for h in slots_by_host}
    return sum(slots_by_host.values()), sum(slots_by_host[h] * each[h] for h in each), each


def _failure(future: distributed.Future, retries: int) -> str:
    error = future.exception()
    if type(error).__name__ == "KilledWorker":
        return _outcome(False, "Internal", f"the worker process for this mesh died before it was done, on "
                                           f"{retries + 1} worker(s) (Dask: KilledWorker)")
    return _outcome(False, "Internal", f"the task for this mesh failed: {type(error).__name__}: {error}")


def _as_given(answer: str, paths: dict) -> str:
    """The outcome with the paths its messages name as the batch was given them: the tasks
    get absolute paths, for workers whose working folder is not the caller's."""
    outcome = json.loads(answer)
    for absolute, given in paths.items():
        if absolute != given:
            outcome["message"] = outcome["message"].replace(absolute, given)
            outcome["warnings"] = [w.replace(absolute, given) for w in outcome["warnings"]]
    return json.dumps(outcome)


def decompose_many(
    paths: Union[str, "os.PathLike[str]", Iterable[Union[str, "os.PathLike[str]"]]],
    out_dir: Union[str, "os.PathLike[str]"],
    client: Optional[distributed.Client] = None,
    *,
    force: bool = False,
    threads: int = 0,
    progress: Any = None,
    **options: Any,
) -> dict:
    """Decompose many meshes on a Dask cluster, as ``sealdec batch`` does on one machine.

    paths
        A folder of meshes (.off .obj .ply .stl), a text file listing them (one a line,
        relative to the list's folder), as ``sealdec batch`` takes; or a list of mesh paths.
    out_dir
        OUTDIR: OUTDIR/<mesh stem>/ per mesh (the folder ``sealdec decompose -o`` writes)
        and OUTDIR/batch.json. New, empty or an earlier batch output (replaced as a whole);
        with ``force`` a folder holding other files too (they are left alone).
    client
        A ``distributed.Client``; None: the current default client, or else a LocalCluster
        of one single-threaded worker process per core for this call.
    threads
        Threads of each mesh's run; 0: the worker machine's cores shared among its task slots.
    progress
        Optional ``progress(done, total, outcome)``, called in this thread as each mesh
        ends; ``outcome`` is a dict with ``ok``, ``message``, ``faces``, ``parts``,
        ``seconds`` and ``warnings``.
    options
        :func:`sealdec.decompose`'s options (proxies, metric, surface_boundary, lambda_,
        concavity, parts, max_parts, min_part, min_score, candidates, neck_saliency, convexity,
        tet_quality, max_tet_volume, no_smooth, exact_cuts, repair, max_memory), with its
        defaults, which are the CLI's.

    Returns the summary written to OUTDIR/batch.json (``sealdec batch``'s, with "workers":
    "dask", "jobs" the cluster's task slots and "threads" the threads of all of them). A
    mesh that fails is in it with its error and exit status. Ctrl-C stops the batch: meshes
    not yet started end as cancelled, running ones at their next cut; batch.json is written
    and :class:`sealdec.CancelledError` raised.
    """
    unknown = sorted(set(options) - set(_OPTION_NAMES))
    if unknown:
        raise InvalidArgumentError(f"unknown option(s) {', '.join(unknown)}; decompose_many takes "
                                   f"{', '.join(n for n in _OPTION_NAMES if n != 'threads')}, force, threads")
    settings = dict(_core.default_options(), **options)
    settings["threads"] = threads
    _core.check_options(settings)
    if isinstance(paths, (str, os.PathLike)):
        source, listed = os.fspath(paths), os.fspath(paths)
    else:
        source, listed = "", [os.fspath(p) for p in paths]
    out_text = os.fspath(out_dir)
    meshes, replacing = _core.plan_batch(listed, out_text, bool(force))

    own_client = None
    if client is None:
        try:
            client = distributed.get_client()
        except ValueError:
            client = own_client = local_client(max(1, len(os.sched_getaffinity(0))))
    try:
        return _run_batch(client, source, meshes, out_text, settings, bool(force), threads, replacing, progress)
    finally:
        if own_client is not None:
            cluster = own_client.cluster
            own_client.close()
            cluster.close()


class _Run:
    """The tasks of one batch: at most one per task slot of the cluster at a time, largest
    file first (as `sealdec batch` hands them out), so that a worker process holds only the
    mesh it runs and its death takes no other mesh with it."""

    def __init__(self, client, meshes, out_text, settings, force, threads, threads_by_host, retries, progress):
        self.client, self.meshes, self.out_text = client, meshes, out_text
        self.out_abs = os.path.abspath(out_text)
        self.task_args = (settings, force, threads, threads_by_host)
        self.retries, self.progress = retries, progress
        self.cancel_name = f"sealdec-cancel-{uuid.uuid4().hex}"
        self.cancel = distributed.Event(self.cancel_name, client=client)
        sizes = [os.path.getsize(m) if os.path.isfile(m) else 0 for m in meshes]
        self.waiting = sorted(range(len(meshes)), key=lambda i: -sizes[i])
        self.running: dict = {}
        self.answers: dict = {}

    def submit_next(self, completed: distributed.as_completed) -> None:
        i = self.waiting.pop(0)
        stem = os.path.splitext(os.path.basename(self.meshes[i]))[0]
        future = self.client.submit(_run_mesh, os.path.abspath(self.meshes[i]), self.out_abs, *self.task_args,
                                    self.cancel_name, key=f"sealdec-{stem}-{uuid.uuid4().hex[:8]}", pure=False)
        self.running[future] = i
        completed.add(future)

    def record(self, future: distributed.Future) -> None:
        i = self.running.pop(future)
        if future.status == "finished":
            answer = _as_given(future.result(), {os.path.abspath(self.meshes[i]): self.meshes[i],
                                                 self.out_abs: self.out_text})
        elif future.status == "cancelled":
            answer = _outcome(False, "Cancelled", "the batch was cancelled before this mesh started")
        else:
            answer = _failure(future, self.retries)
        self.answers[i] = answer
        if self.progress is not None:
            self.progress(len(self.answers), len(self.meshes), json.loads(answer))

    def run(self, slots: int) -> bool:
        """Runs every mesh; returns whether Ctrl-C cancelled the batch."""
        completed = distributed.as_completed(loop=self.client.loop)
        try:
            while self.waiting and len(self.running) < slots:
                self.submit_next(completed)
            for future in completed:
                self.record(future)
                if self.waiting:
                    self.submit_next(completed)
            return False
        except KeyboardInterrupt:
            # The meshes not handed out stay unanswered (cancelled); the running ones stop at
            # their next cut and answer, unless a second Ctrl-C gives up on them.
            self.waiting.clear()
            self.cancel.set()
            try:
                for future in completed:
                    self.record(future)
            except KeyboardInterrupt:
                self.client.cancel(list(self.running))
            return True


def _run_batch(client, source, meshes, out_text, settings, force, threads, replacing, progress) -> dict:
    slots, total_threads, threads_by_host = _cluster_threads(client, threads)
    retries = client.run_on_scheduler(lambda dask_scheduler: dask_scheduler.allowed_failures)
    run = _Run(client, meshes, out_text, settings, force, threads, threads_by_host, retries, progress)
    start = time.monotonic()
    try:
        cancelled = run.run(slots)
    finally:
        try:
            run.cancel.clear()  # the scheduler keeps an Event while it is set
        except Exception:  # the scheduler may be gone; nothing else to clean up then
            pass
    wall = time.monotonic() - start
    answers = [run.answers.get(i, _outcome(False, "Cancelled", "the batch was cancelled before this mesh started"))
               for i in range(len(meshes))]
    summary = _core.finish_batch(source, out_text, "dask", min(slots, len(meshes)), total_threads, meshes, answers,
                                 wall, replacing)
    if cancelled:
        raise CancelledError(f"{summary['succeeded']} of {len(meshes)} meshes finished "
                             f"(see {os.path.join(out_text, 'batch.json')})")
    return summary
