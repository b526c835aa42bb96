"""The client side of `render --cluster`: connect, skip what is done, submit ranges, follow them.

1. The frames of ``--frames`` that the manifest (or a worker's record) says are done and valid
   are skipped: re-running the same command resumes.
2. The timeline is scattered once to every worker; each task is a run of frames of it.
3. Without ``--chunk-frames``, one single-frame task per worker measures the cost of a frame
   (GL context and scene set-up excluded), and the rest is cut into tasks of about
   ``plan.TARGET_TASK_S`` seconds (``plan.chunk_frames``).
4. Every task is submitted with ``retries`` (an exception in a task); a worker that dies is
   handled by the scheduler, which runs its unfinished tasks on another worker (up to
   ``distributed.scheduler.allowed-failures`` times, default 3), and the new attempt takes the
   frames the dead one finished from their records.
5. A rich progress bar on stderr follows the futures: frames done, frames/s, time left.
"""

from __future__ import annotations

import logging
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from domepilot.console.errors import FarmError, FarmRunError
from domepilot.console.farm import manifest
from domepilot.console.farm.job import RenderJob, job_key, renderer_version, timeline_from_frames
from domepilot.console.farm.mux import mux_mp4
from domepilot.console.farm.plan import ClusterSpec, chunk_frames, split_runs
from domepilot.engine.errors import MissingExtraError
from domepilot.engine.optional import import_optional

RETRIES = 2                   # re-runs of a range whose task raised (a full disk, a GL fault)
CONNECT_TIMEOUT_S = 20.0
WAIT_FOR_WORKERS_S = 60.0
MANIFEST_EVERY_S = 5.0


def require_dask() -> Any:
    """``distributed``, or FarmError (exit 2) saying what to install."""
    try:
        return import_optional("distributed", "farm", "render --cluster")
    except MissingExtraError as exc:
        raise FarmError(str(exc)) from exc   # the same words (what to install), exit status 2


@dataclass
class FarmSummary:
    """What a cluster render did. ``rendered``: frames drawn in this run; ``reused``: frames a
    killed attempt had finished; ``skipped``: done by an earlier run; ``peak_rss_bytes``: the
    largest peak resident memory any worker process reported."""

    frames: dict[int, dict] = field(default_factory=dict)
    rendered: int = 0
    reused: int = 0
    skipped: int = 0
    tasks: int = 0
    chunk: int = 0
    frame_s: float | None = None
    peak_rss_bytes: int = 0
    workers: int = 0
    setups: int = 0
    render_wall_s: float = 0.0
    wall_s: float = 0.0
    video: Path | None = None


def _open(spec: ClusterSpec, distributed: Any) -> tuple[Any, Any]:
    """(client, cluster or None) for ``spec``."""
    if spec.kind == "local":
        cluster = distributed.LocalCluster(n_workers=spec.workers, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR)
        return distributed.Client(cluster), cluster
    try:
        client = distributed.Client(spec.address, timeout=f"{CONNECT_TIMEOUT_S:g}s")
    except (OSError, TimeoutError) as exc:
        raise FarmError(f"--cluster {spec.address}: cannot reach the Dask scheduler ({exc}); start "
                        f"one with `dask scheduler` and workers with `dask worker {spec.address}`") from None
    try:
        client.wait_for_workers(1, timeout=WAIT_FOR_WORKERS_S)
    except (TimeoutError, OSError):
        client.close()
        raise FarmError(f"--cluster {spec.address}: no worker joined the scheduler within "
                        f"{WAIT_FOR_WORKERS_S:g} s (start them with `dask worker {spec.address}`)") from None
    return client, None


def render_on_cluster(spec: ClusterSpec, frames: list, wanted: range, settings: Any, scene_at: Any,
                      out_dir: str | Path, fmt: str = "png", fps: float = 30.0,
                      chunk: int | None = None, progress: bool = True,
                      video_name: str = "frames", log: Any = None, client: Any = None,
                      overwrite: bool = False) -> FarmSummary:
    """Render ``wanted`` frames of the timeline ``frames`` (``console.runner.Frame``) on a cluster.

    ``fmt`` png, jpg or tga; ``mp4``: PNG frames, then one video muxed from them. ``client``: a
    connected ``distributed.Client`` to use (and leave open) instead of opening ``spec``; its
    workers keep their GL contexts and scenes from one call to the next. ``overwrite``: forget
    the manifest and the records, so every frame is rendered again. Returns a
    :class:`FarmSummary`; raises FarmError (bad option, no scheduler) or FarmRunError.
    """
    distributed = require_dask()
    from domepilot.console.farm.worker import PLUGIN_NAME, FarmPlugin, render_range  # here: distributed only when used

    log = log or (lambda msg: print(f"domepilot render: {msg}", file=sys.stderr))
    t_start = time.perf_counter()
    frame_fmt = "png" if fmt == "mp4" else fmt
    out = Path(out_dir).resolve()
    timeline = timeline_from_frames(frames)
    job = RenderJob(settings, scene_at, str(out), frame_fmt, job_key(settings, frame_fmt, scene_at, timeline),
                    renderer_version())
    summary = FarmSummary()
    manifest.remove_stale_parts(out)
    if overwrite:
        manifest.forget(out)
    before = manifest.done_frames(out, list(wanted), job.job_key, job.renderer_version)
    summary.frames.update(before)
    summary.skipped = len(before)
    todo = [i for i in wanted if i not in before]
    if before:
        log(f"{len(before)} of {len(wanted)} frames are done already (manifest {out / manifest.MANIFEST_NAME})")
    extra = {"fps": fps, "fmt": frame_fmt, "size_px": list(settings.output_size),
             "projection": settings.projection}
    if todo:
        _run(spec, distributed, job, timeline, todo, chunk, progress, summary, out, extra, log,
             FarmPlugin, PLUGIN_NAME, render_range, client)
        manifest.remove_stale_parts(out)       # every task has ended: left only by killed writers
    missing = [i for i in wanted if i not in summary.frames]
    manifest.write_manifest(out, job.job_key, job.renderer_version, summary.frames, extra)
    if missing:
        raise FarmRunError(f"{len(missing)} frames were not rendered (first: {missing[0]})")
    if fmt == "mp4":
        summary.video = mux_mp4(out, wanted, fps, video_name)
    summary.wall_s = time.perf_counter() - t_start
    return summary


def _run(spec: ClusterSpec, distributed: Any, job: RenderJob, timeline: tuple, todo: list[int],
         chunk: int | None, progress: bool, summary: FarmSummary, out: Path, extra: dict, log: Any,
         plugin_cls: Any, plugin_name: str, task: Any, given_client: Any = None) -> None:
    client, cluster = (given_client, None) if given_client is not None else _open(spec, distributed)
    last_manifest = time.monotonic()
    futures: list = []
    try:
        try:        # only once the cluster is there: a scheduler out of reach leaves nothing behind
            (out / manifest.RECORD_DIR).mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise FarmError(f"cannot create output folder {out}: {exc}") from None
        present = client.run(_has_plugin, plugin_name)
        if not present or not all(present.values()):     # registering again would reset the GL state
            client.register_plugin(plugin_cls(), name=plugin_name)
        summary.workers = len(client.scheduler_info().get("workers", {}))
        shipped = client.scatter(timeline, broadcast=True, hash=False)
        bar = _Bar(progress, total=summary.skipped + len(todo), done=summary.skipped)
        t0 = time.perf_counter()
        setups: dict[int, int] = {}   # worker pid -> GL contexts and scenes it made
        ranges: dict[str, tuple[int, ...]] = {}

        def submit(run: tuple[int, ...], worker: str | None = None) -> Any:
            # A probe goes to a given worker (elsewhere only if that one is lost): every worker
            # sets up its context and scene while the frame cost is measured.
            key = f"render-{job.job_key}-{run[0]}-{run[-1]}"
            ranges[key] = run
            return client.submit(task, job, shipped, run, key=key, retries=RETRIES, pure=False,
                                 workers=worker, allow_other_workers=worker is not None)

        def take(future: Any) -> dict:
            try:
                result = future.result()
            except Exception as exc:  # noqa: BLE001 - a range that failed on every try
                run = ranges.get(future.key, ())
                where = f"frames {run[0]}..{run[-1]}" if run else str(future.key)
                raise FarmRunError(f"{where} failed on the cluster after {RETRIES} retries: "
                                   f"{type(exc).__name__}: {exc}") from exc
            for rec in result["frames"]:
                summary.frames[int(rec["frame"])] = rec
            summary.rendered += result["rendered"]
            summary.reused += result["reused"]
            summary.peak_rss_bytes = max(summary.peak_rss_bytes, result["peak_rss_bytes"])
            setups[result["pid"]] = result["setups"]
            summary.setups = sum(setups.values())
            bar.advance(len(result["frames"]), summary.rendered / max(time.perf_counter() - t0, 1e-9))
            return result

        with bar:
            rest, probe = list(todo), []
            if chunk is None:
                addresses = sorted(client.scheduler_info().get("workers", {}))
                probe, rest = rest[:len(addresses)], rest[len(addresses):]
                futures = [submit((i,), addr) for i, addr in zip(probe, addresses)]
                costs = [r["render_s"] / r["rendered"] for r in map(take, futures) if r["rendered"]]
                summary.frame_s = statistics.median(costs) if costs else None
                chunk = chunk_frames(summary.frame_s or 0.0, len(rest), summary.workers)
            summary.chunk = chunk
            runs = split_runs(rest, chunk) if rest else []
            futures = [submit(run) for run in runs]
            summary.tasks = len(probe) + len(runs)
            for future in distributed.as_completed(futures):
                take(future)
                if time.monotonic() - last_manifest > MANIFEST_EVERY_S:
                    manifest.write_manifest(out, job.job_key, job.renderer_version, summary.frames, extra)
                    last_manifest = time.monotonic()
        summary.render_wall_s = time.perf_counter() - t0
    finally:
        for f in futures:
            f.cancel()
        if given_client is None:
            client.close()
            if cluster is not None:
                cluster.close()
            manifest.remove_stale_parts(out)


def _has_plugin(name: str, dask_worker: Any = None) -> bool:
    """Run on each worker: is the farm plugin set up there?"""
    return dask_worker is not None and name in dask_worker.plugins


class _Bar:
    """A rich progress bar on stderr (frames done, frames/s, time left), or nothing."""

    def __init__(self, enabled: bool, total: int, done: int) -> None:
        self.enabled, self.total, self.done = enabled, total, done
        self._progress: Any = None

    def __enter__(self) -> _Bar:
        if self.enabled:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

            self._progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                                      TextColumn("{task.fields[fps]:.2f} frames/s"), TimeRemainingColumn(),
                                      console=Console(stderr=True))
            self._progress.__enter__()
            self._task = self._progress.add_task("rendering on the cluster", total=self.total,
                                                 completed=self.done, fps=0.0)
        return self

    def advance(self, n: int, fps: float) -> None:
        if self._progress is not None:
            self._progress.update(self._task, advance=n, fps=fps)

    def __exit__(self, *exc: Any) -> None:
        if self._progress is not None:
            self._progress.__exit__(*exc)
