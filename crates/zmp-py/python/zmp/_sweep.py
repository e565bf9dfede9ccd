"""``zmp.sweep``: a parameter sweep, serially or on any ``concurrent.futures.Executor``.

The points are planned and validated in Rust (zmp-scenario's grid, the same as ``zmp
sweep``'s, with the same limits: ``zmp.SWEEP_LIMITS``) before anything runs, and made one at
a time as they run: a sweep's memory does not depend on its number of points (only the rows
it returns grow). Each point is a plain dict (the scenario text with its values set, the
seed, the model directory), so it pickles to another process or machine, and each row is the
row ``zmp sweep`` writes as CSV.
"""

from __future__ import annotations

import os
from collections import deque
from concurrent.futures import Executor, Future
from typing import Any, Deque, Dict, Iterable, Iterator, List, Optional, Sequence, Union, cast

from . import _zmp
from .types import SweepRow


def run_point(point: Dict[str, Any]) -> SweepRow:
    """Runs one point of a sweep and returns its row (what an executor's workers call; a
    module-level function, so it pickles by name)."""
    return cast(SweepRow, _zmp.sweep_run(point))


#: How many points an executor holds at once (submitted, not yet returned): the points are
#: made as the executor takes them, not all before the first runs.
WINDOW = 64


def _bounded_map(executor: Executor, points: Iterable[Dict[str, Any]]) -> Iterator[SweepRow]:
    """The rows of ``points`` run on ``executor``, in order, with at most ``WINDOW`` points
    submitted at a time (``Executor.map`` submits every point before the first returns)."""
    pending: Deque["Future[SweepRow]"] = deque()
    try:
        for p in points:
            pending.append(executor.submit(run_point, p))
            if len(pending) >= WINDOW:
                yield pending.popleft().result()
        while pending:
            yield pending.popleft().result()
    finally:
        for f in pending:
            f.cancel()


def sweep(
    scenario: Union[Dict[str, Any], str, "os.PathLike[str]"],
    grid: Dict[str, Sequence[Any]],
    *,
    seeds: Optional[Iterable[int]] = None,
    executor: Optional[Executor] = None,
    max_steps: Optional[int] = None,
) -> List[SweepRow]:
    """Runs ``scenario`` (a dict, TOML text, path or built-in name, as ``run_scenario`` takes
    it) at every combination of ``grid`` (``{dotted key: [values]}``, e.g.
    ``{"sim.controller.gain": [5, 10], "sim.disturbances.1.force.0": [1.0, 2.0]}``; the
    first key is the outermost loop) times ``seeds`` (default: the scenario's seed).

    Returns one dict per run (a ``types.SweepRow``), in grid order: ``index``, ``seed``, the
    swept keys (which a TypedDict cannot declare: read them through
    ``typing.cast(Mapping[str, object], row)``), the summary
    figures (SI units; ``None`` where a figure has no data) and ``expectations_ok``: the rows
    ``zmp sweep`` writes. Each value is validated before any runs (a bad value is a
    ``zmp.ConfigError`` naming the key and the value), and so is every combination of a grid
    of at most 1024 (a larger grid's each when its first point is made). ``seeds`` may be any
    iterable of ints (a ``range`` is held as its ends); a sweep past ``zmp.SWEEP_LIMITS``
    (seeds, keys, points) is a ``zmp.ConfigError``.

    ``executor``: any ``concurrent.futures.Executor`` runs the points, e.g.
    ``ProcessPoolExecutor(4)`` or a Dask cluster's ``Client(...).get_executor()``; the rows
    are the same as the serial ones. Without one the points run here, one after the other,
    each with the interpreter released. A worker on another machine needs the same zmp
    installed, and the model file at the same path unless the model is ``builtin:``.
    """
    points = _zmp.sweep_points(scenario, dict(grid), seeds=seeds, max_steps=max_steps)
    if executor is None:
        return [run_point(p) for p in points]
    return list(_bounded_map(executor, points))
