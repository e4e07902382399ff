"""Gait tables per protocol for the hormone controller, and its default (general)."""

from __future__ import annotations

import warnings
from typing import cast

import pytest

from hormodular.controller import (
    GaitTable,
    OscillatorLimitWarning,
    bundled_gait_table,
    discover,
)
from hormodular.controller.role_table import RoleGaitTable, bundled_role_library
from hormodular.robots import load_robot
from hormodular.sim.errors import SimError
from hormodular.sim.gaits import wave_gait
from hormodular.sim.hormone_episode import hormone_tables


def test_general_tables_are_the_bundled_ones_plus_the_robots_own_rekeyed() -> None:
    snake = load_robot("Kusanagi-3")
    tables, frequencies = hormone_tables(snake, None, 1.0)
    assert set(cast("dict[str, RoleGaitTable]", tables)) == set(bundled_role_library())
    assert frequencies.entries == {}
    wave = wave_gait(snake, 60.0, 0.0, 120.0)
    tables, _ = hormone_tables(snake, wave, 0.5)
    signature = discover(snake, protocol="general").signature
    own = cast("dict[str, RoleGaitTable]", tables)[signature]  # the general protocol's
    assert own.frequency_hz == 0.5
    thesis_ids = discover(snake, protocol="thesis").ids
    roles = {m.index: m.role_id for m in discover(snake, protocol="general").modules}
    for index, role in roles.items():  # each module keeps its own row
        assert own.lookup(role) == wave.lookup(thesis_ids[index])


def test_thesis_tables_are_the_gait_table_and_the_configurations_frequency() -> None:
    tripod = load_robot("MultiDof-7-tripod")
    table = bundled_gait_table("MultiDof-7-tripod")
    tables, frequencies = hormone_tables(tripod, table, 1.25, protocol="thesis")
    assert tables is table
    assert frequencies.entries == {1: 1.25}  # thesis: config 1


def test_bad_combinations_are_errors() -> None:
    tripod = load_robot("MultiDof-7-tripod")
    with pytest.raises(SimError, match="general protocol"):
        hormone_tables(tripod, GaitTable(), 1.0, protocol="thesis", role_tables={"s": object()})  # type: ignore[dict-item]  # the error under test
    with pytest.raises(SimError, match="needs a gait table"):
        hormone_tables(tripod, None, 1.0, protocol="thesis")
    with pytest.raises(SimError, match="unknown protocol"):
        hormone_tables(tripod, None, 1.0, protocol="ping")  # type: ignore[arg-type]  # under test


@pytest.mark.slow
def test_evaluate_gait_runs_the_general_protocol_unless_told() -> None:
    from hormodular.sim import evaluate_gait
    from hormodular.sim.gaits import default_gait

    tripod = load_robot("MultiDof-7-tripod")
    _, gait, frequency = default_gait(tripod)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OscillatorLimitWarning)
        general = evaluate_gait(tripod, gait, frequency, time_s=1.0, controller="hormone")
        thesis = evaluate_gait(
            tripod, gait, frequency, time_s=1.0, controller="hormone", protocol="thesis"
        )
    assert general.ids == discover(tripod, protocol="general").ids
    assert thesis.ids == discover(tripod, protocol="thesis").ids
    assert general.configuration_id == thesis.configuration_id == 1
