"""The nominal scenario data shared by an ensemble's tasks is read-only, and copies of it are not."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

pytest.importorskip("pyarrow")

from rigidmotion.errors import InvalidValueError
from rigidmotion.examples import load_example
from rigidmotion.montecarlo import InProcessExecutor, Normal, run_ensemble
from rigidmotion.montecarlo.dispersions import apply_dispersions
from rigidmotion.montecarlo.frozen import FrozenDict, FrozenList, frozen

MUTATIONS = [
    lambda d: d.__setitem__("body", {}),
    lambda d: d["body"].update(mass=1.0),
    lambda d: d["body"].pop("mass"),
    lambda d: d["initial"]["position"].__setitem__(2, 5.0),
    lambda d: d["initial"]["position"].append(1.0),
    lambda d: d["initial"]["position"].__iadd__([1.0]),
    lambda d: d["forces"].sort(key=str),
    lambda d: d.clear(),
]


class Spy(InProcessExecutor):
    def __init__(self) -> None:
        self.tasks: list = []

    def imap_unordered(self, function, items):
        for item in items:
            self.tasks.append(item)
            yield function(item)


def test_the_tasks_share_one_read_only_copy_of_the_data(tmp_path) -> None:
    spy = Spy()
    run_ensemble(load_example("ballistic"), {"body.mass": Normal(0.01)}, 6, 1, tmp_path / "mc.parquet",
                 executor=spy, chunk_size=2, progress=False)  # fmt: skip
    first = spy.tasks[0].data
    assert len(spy.tasks) == 3 and all(task.data is first for task in spy.tasks)
    assert isinstance(first, FrozenDict) and isinstance(first["initial"]["position"], FrozenList)
    with pytest.raises(InvalidValueError, match=r"read-only \(dict.__setitem__\)"):
        first["body"]["mass"] = 2.0


@pytest.mark.parametrize("mutate", MUTATIONS)
def test_every_mutation_is_refused_and_copies_are_mutable(mutate) -> None:
    nominal = load_example("sounding-rocket").data
    data = frozen(nominal)
    with pytest.raises(InvalidValueError, match="shared scenario data is read-only"):
        mutate(data)
    assert data == nominal  # unchanged
    rng = np.random.default_rng(0)
    for changed in (copy.deepcopy(data), apply_dispersions(data, {"body.mass": Normal(0.1)}, rng)[0]):
        mutate(changed)  # a copy (what a run changes) is ordinary data
    assert data == nominal


def test_the_frozen_data_pickles_and_copies_as_what_it_is() -> None:
    nominal = load_example("sounding-rocket").data
    data = frozen(nominal)
    again = pickle.loads(pickle.dumps(data))
    assert again == nominal and isinstance(again, FrozenDict) and isinstance(again["forces"], FrozenList)
    assert type(copy.copy(data)) is dict and type(copy.deepcopy(data)["forces"]) is list
    assert type(dict(data)) is dict and type(list(data["forces"])) is list


def test_arrays_and_lists_inside_tuples_are_frozen_too() -> None:
    # Data built in Python (not read from TOML) can hold NumPy arrays and tuples of lists: a task
    # must not be able to change those in place either; a deep copy is writable again.
    source = {"table": np.array([1.0, 2.0]), "pair": ([1.0], 2.0)}
    data = frozen(source)
    with pytest.raises(ValueError, match="read-only"):
        data["table"][0] = 5.0
    with pytest.raises(InvalidValueError, match="read-only"):
        data["pair"][0].append(3.0)
    source["table"][0] = 7.0  # the frozen copy is its own
    assert data["table"][0] == 1.0
    changed = copy.deepcopy(data)
    changed["table"][0] = 5.0
    changed["pair"][0].append(3.0)
    assert changed["table"][0] == 5.0 and changed["pair"][0] == [1.0, 3.0]
