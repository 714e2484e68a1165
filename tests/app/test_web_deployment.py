"""The fe job stores the deployment, and the Web page animates it without a replay: the stored
frames (read back from the store) are the replayed run's snapshots, frame for frame."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from dashboard_seed import fe_record

from app.deployment import deployment_animation, stored_animation
from workbench.jobs.fe import DEPLOYMENT_FRAMES, execute, stored_deployment
from workbench.store import open_store


@pytest.fixture(scope="module")
def stored_and_replayed(tmp_path_factory):
    store = open_store(f"sqlite:///{tmp_path_factory.mktemp('web') / 'runs.db'}")
    record = store.load(store.save(fe_record()))
    store.close()
    _, objects = execute(record.case, record.case_name, {"compare": False})
    return record, objects["model"], objects["result"]


def test_stored_frames_are_the_replayed_snapshots(stored_and_replayed):
    record, model, result = stored_and_replayed
    web, snapshots = stored_deployment(record)
    count = len(result.snapshots)
    picks = np.unique(np.linspace(0, count - 1, min(count, DEPLOYMENT_FRAMES)).astype(int))
    assert picks[0] == 0 and picks[-1] == count - 1
    np.testing.assert_array_equal(snapshots.snapshots, result.snapshots[picks])
    np.testing.assert_array_equal(snapshots.snapshot_times, result.snapshot_times[picks])
    np.testing.assert_array_equal(web.bars, model.bars)
    np.testing.assert_array_equal(web.tip_nodes, model.tip_nodes)
    assert web.hub_radius == model.hub_radius


def test_stored_animation_equals_the_replayed_one(stored_and_replayed):
    record, model, result = stored_and_replayed
    stored, replayed = stored_animation(record), deployment_animation(model, result)
    assert len(stored.frames) == len(replayed.frames) == len(result.snapshots)
    for mine, theirs in zip(stored.frames, replayed.frames, strict=True):
        assert mine.name == theirs.name
        for trace, reference in zip(mine.data, theirs.data, strict=True):
            np.testing.assert_array_equal(np.asarray(trace.x), np.asarray(reference.x))
            np.testing.assert_array_equal(np.asarray(trace.y), np.asarray(reference.y))
    assert [b.label for b in stored.layout.updatemenus[0].buttons] == ["play", "pause"]


def test_runs_stored_without_frames_have_no_stored_animation(stored_and_replayed):
    record = stored_and_replayed[0]
    trajectories = {"history": record.trajectories["history"]}
    payload = {key: value for key, value in record.payload.items() if key != "deployment"}
    old = dataclasses.replace(record, trajectories=trajectories, payload=payload)
    assert stored_deployment(old) is None and stored_animation(old) is None
