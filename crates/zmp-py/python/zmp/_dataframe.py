"""``zmp.to_dataframe``: zmp's results as a pandas ``DataFrame`` (pandas is optional)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Mapping, Sequence, Union, cast

import numpy as np
import numpy.typing as npt

from .types import ControllerRun, RunResult, SweepRow

if TYPE_CHECKING:
    # pandas ships no type information (pandas-stubs has it): without those stubs the frame
    # is typed Any, with them a DataFrame.
    import pandas  # type: ignore[import-untyped, import-not-found, unused-ignore]

#: What ``to_dataframe`` takes.
Tabular = Union[
    RunResult,
    ControllerRun,
    Mapping[str, npt.NDArray[Any]],
    Sequence[SweepRow],
    Sequence[Mapping[str, Any]],
]


def _pandas() -> Any:
    try:
        import pandas
    except ImportError as e:
        raise ImportError(
            "zmp.to_dataframe needs pandas, which is not installed: `pip install pandas` "
            "(zmp itself does not depend on it; the results are plain dicts of numpy arrays)"
        ) from e
    return pandas


def to_dataframe(result: Tabular) -> pandas.DataFrame:
    """A ``pandas.DataFrame`` of a zmp result; needs pandas (``ImportError`` saying so
    otherwise).

    - ``run_scenario(...)``: one row per kept tick, one column per sample column (the
      signal-table paths, e.g. ``momentum.true``; SI units), each in its dtype (float64,
      ``sim.status`` uint32, ``sim.fallen`` bool). The run's summary, metadata, joint names,
      events and fall time are in ``df.attrs``.
    - ``MomentumController.run(...)`` or any dict of equal-length 1-D arrays: one column per
      key.
    - A list of dicts (the rows of a sweep): one row per dict.

    The arrays are copied, so the frame does not alias zmp's result. Raises ``ValueError`` for
    columns of different lengths or not 1-D, ``TypeError`` for anything else.
    """
    pd = _pandas()
    if isinstance(result, Mapping):
        data = cast(Mapping[str, Any], result)
        attrs: dict[str, Any] = {}
        columns: Mapping[str, Any] = data
        if "samples" in data:
            columns = data["samples"]
            attrs = {k: v for k, v in data.items() if k != "samples"}
        lengths = set()
        for name, values in columns.items():
            array = np.asarray(values)
            if array.ndim != 1:
                raise ValueError(
                    f"column `{name}` has shape {array.shape}: to_dataframe takes 1-D columns"
                )
            lengths.add(len(array))
        if len(lengths) > 1:
            raise ValueError(f"the columns have different lengths: {sorted(lengths)}")
        frame: pandas.DataFrame = pd.DataFrame(
            {k: np.array(v, copy=True) for k, v in columns.items()}
        )
        frame.attrs.update(attrs)
        return frame
    if isinstance(result, Sequence) and not isinstance(result, (str, bytes)):
        if not all(isinstance(row, Mapping) for row in result):
            raise TypeError("to_dataframe takes a list of dicts (sweep rows), not of other things")
        rows: pandas.DataFrame = pd.DataFrame.from_records([dict(row) for row in result])
        return rows
    raise TypeError(
        "to_dataframe takes a run_scenario result, a dict of 1-D arrays or a list of dicts, "
        f"not {type(result).__name__}"
    )
