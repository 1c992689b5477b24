"""Grid expansion and point keys (a point is named by its canonical config)."""

from __future__ import annotations

import numpy as np
import pytest

from cellshell.sweep.config import SweepError, load_sweep, sweep_from_dict
from cellshell.sweep.grid import axis_values, expand, parse_shard, point_key, select_shard
from cellshell.sweep.config import Axis

from .helpers import CONFIGS, toy_sweep


def _keys(d):
    return [p.key for p in expand(sweep_from_dict(d)).points]


def test_same_config_same_keys_and_order():
    a, b = expand(toy_sweep((3, 2, 2))), expand(toy_sweep((3, 2, 2)))
    assert [p.key for p in a.points] == [p.key for p in b.points]
    assert len({p.key for p in a.points}) == 12
    assert all(len(p.key) == 16 and int(p.key, 16) >= 0 for p in a.points)
    # C order, last axis fastest
    assert a.points[0].grid_index == (0, 0, 0) and a.points[1].grid_index == (0, 0, 1)
    assert a.points[1].coords == {"cell.E_c": 5.0, "cell.t_c": 0.15, "cell.gamma": 0.9}


def test_spellings_of_the_same_value_give_the_same_key():
    base = {"experiment": "ma", "base": str(CONFIGS / "ma_quick.yaml")}
    k1 = _keys({**base, "set": {"solver.F_res": 1e-3, "ma.P_max": 0.25},
                "axes": {"cell.E_c": {"values": [5, 20]}}})
    k2 = _keys({**base, "set": {"solver.F_res": 0.001, "ma.P_max": "250 Pa"},
                "axes": {"cell.E_c": {"values": ["5000 Pa", "20 kPa"]}}})
    k3 = _keys({**base, "set": {"solver.F_res": "1 pN", "ma.P_max": "0.25 kPa"},
                "axes": {"cell.E_c": {"start": "5 kPa", "stop": 20, "num": 2}}})
    assert k1 == k2 == k3
    k4 = _keys({**base, "set": {"solver.F_res": 0.002, "ma.P_max": 0.25},
                "axes": {"cell.E_c": {"values": [5, 20]}}})
    assert set(k4).isdisjoint(k1)


def test_linspace_roundoff_does_not_change_keys():
    # 0.15 + k*step computed by linspace vs typed values
    a = expand(toy_sweep((1, 3, 1)))
    typed = sweep_from_dict({"experiment": "toy", "base": str(CONFIGS / "ma_quick.yaml"), "axes": {
        "cell.E_c": {"values": [5]}, "cell.t_c": {"values": [0.15, 0.4, 0.65]}, "cell.gamma": {"values": [0]}}})
    assert [p.key for p in a.points] == [p.key for p in expand(typed).points]


def test_output_section_and_key_order_do_not_enter_the_key():
    c = {"cell": {"E_c": 15.0, "t_c": 0.3}, "output": {"vtk_every": 0.0}}
    d = {"output": {"vtk_every": 1.0}, "cell": {"t_c": 0.3, "E_c": 15.0}}
    assert point_key(c) == point_key(d)
    assert point_key(c) != point_key({"cell": {"E_c": 15.0, "t_c": 0.31}})
    assert point_key(c, 0) != point_key(c, 1)


def test_axes_log_spacing_and_errors():
    v = axis_values(Axis(start=0.15, stop=0.65, num=5, spacing="log"), "um")
    assert np.allclose(np.diff(np.log(v)), np.log(0.65 / 0.15) / 4)
    with pytest.raises(SweepError, match="log spacing"):
        axis_values(Axis(start=0, stop=0.9, num=15, spacing="log"), "nN/um")
    with pytest.raises(SweepError, match="start, stop and num"):
        sweep_from_dict({"experiment": "ma", "axes": {"cell.E_c": {"start": 1, "num": 3}}})
    with pytest.raises(SweepError, match="cannot read|length|pressure"):
        axis_values(Axis(values=["3 m"]), "kPa", "cell.E_c")
    with pytest.raises(SweepError, match="exactly one of"):
        sweep_from_dict({"experiment": "ma"})
    with pytest.raises(SweepError, match="E_c"):  # validated by the Config: E_c > 0
        expand(sweep_from_dict({"experiment": "ma", "axes": {"cell.E_c": {"values": [-1, 2]}}}))


def test_repeats_get_distinct_keys():
    g = expand(toy_sweep((2, 1, 1), repeats=3))
    assert len(g.points) == 6 and len({p.key for p in g.points}) == 6
    assert [p.repeat for p in g.points] == [0, 1, 2, 0, 1, 2]


def test_shards_partition_the_points():
    pts = expand(toy_sweep((2, 2, 2))).points
    shards = [select_shard(pts, parse_shard(f"{k}/3")) for k in (1, 2, 3)]
    assert sorted(p.index for s in shards for p in s) == list(range(8))
    assert [p.index for p in shards[1]] == [1, 4, 7]
    for bad in ("0/3", "4/3", "x", "1-3"):
        with pytest.raises(SweepError):
            parse_shard(bad)


@pytest.mark.parametrize("name,shape,vertices", [("sweep_ma_quick.yaml", (4, 4, 4), 642),
                                                 ("sweep_ma_paper.yaml", (15, 15, 15), 2562)])
def test_shipped_sweep_configs(name, shape, vertices):
    g = expand(load_sweep(CONFIGS / name))
    assert g.shape == shape and len(g.points) == int(np.prod(shape))
    assert g.names == ["cell.E_c", "cell.t_c", "cell.gamma"]
    assert [(v[0], v[-1]) for v in g.values] == [(5, 35), (0.15, 0.65), (0, 0.9)]
    assert g.points[0].config["mesh"]["vertices"] == vertices
