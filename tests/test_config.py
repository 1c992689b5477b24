"""Config models, unit parsing, overrides, error messages and the shipped configs/ files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from cellshell import config as C
from cellshell.config import (Config, ConfigError, apply_overrides, canonical_dict, config_from_dict,
                              dump_yaml, field_units, load_config, markdown_table)
from cellshell.units import Quantity, UnitError, pretty_unit, to_canonical, unit_of, ureg

# ----------------------------------------------------------------------------- units


@pytest.mark.parametrize("value, unit, expected", [
    (15, "kPa", 15.0),
    ("15", "kPa", 15.0),
    ("1e-3", "1/s", 1e-3),
    ("250 Pa", "kPa", 0.25),
    ("50 nm", "um", 0.05),
    ("1.0 Pa*s", "kPa*s", 0.001),
    ("5 Pa s", "kPa*s", 0.005),
    ("0.4 mN/m", "nN/um", 0.4),
    ("25 Pa/s", "kPa/s", 0.025),
    ("5 pN", "nN", 0.005),
    ("0.75 ms", "s", 0.00075),
    ("40 kPa/um", "kPa/um", 40.0),
    ("0.1 kPa*s/um", "kPa*s/um", 0.1),
    ("2 um/s", "um/s", 2.0),
    ("1/3", "", 1 / 3),
    ("5 %", "", 0.05),
])
def test_to_canonical_converts(value, unit, expected):
    assert to_canonical(value, unit) == expected  # exact: conversions are rounded to 12 digits


@pytest.mark.parametrize("value, unit, words", [
    ("3 m", "kPa", ["'3 m' is a length", "expected a pressure in kPa", '"15 kPa"']),
    ("5 Pa", "nN/um", ["is a pressure", "tension in nN/µm"]),
    ("2 s", "", ["is a time", "dimensionless"]),
    ("0.5", "kPa", None),
    ("3 blorps", "um", ["cannot read", "length in µm"]),
    ("a", "nN", ["'a' is not a number", "force in nN"]),          # pint would read a year
    ("kPa", "kPa", ["'kPa' is not a number"]),
    (True, "s", ["boolean"]),
    ([1], "s", ["not a number"]),
])
def test_to_canonical_errors(value, unit, words):
    if words is None:
        assert to_canonical(value, unit) == 0.5
        return
    with pytest.raises(UnitError) as err:
        to_canonical(value, unit)
    assert isinstance(err.value, ValueError)
    for w in words:
        assert w in str(err.value)


def test_wrong_dimension_message_matches_spec():
    expected = r"""^'3 m' is a length; expected a pressure in kPa \(e.g. 15 or "15 kPa"\)$"""
    with pytest.raises(ValueError, match=expected):
        to_canonical("3 m", "kPa")


def test_quantity_annotation_records_unit():
    from pydantic import BaseModel

    class M(BaseModel):
        E: Quantity("kPa", gt=0) = 15.0
        T: Quantity("s", gt=0) | None = None

    assert M(E="250 Pa").E == 0.25
    f = M.model_fields
    assert unit_of(f["E"].annotation, f["E"].metadata) == "kPa"
    assert unit_of(f["T"].annotation, f["T"].metadata) == "s"


def test_every_field_unit_is_pint_parseable():
    units = field_units()
    for key, unit in units.items():
        ureg.Quantity(1.0, unit or "dimensionless")  # must not raise
        assert pretty_unit(unit) or unit == ""
    assert units["cell.E_c"] == "kPa"
    assert units["ma.k_p"] == "kPa/um"
    assert units["ma.rate"] == "kPa/s"
    assert units["contact.lambda_n"] == "kPa*s/um"
    assert units["dpa.forces"] == "nN"
    assert units["mesh.vertices"] == ""


# ----------------------------------------------------------------------------- defaults


def test_defaults_are_table_1_and_s3():
    c = Config()
    assert (c.cell.R, c.cell.E_c, c.cell.t_c, c.cell.gamma, c.cell.K) == (6.0, 15.0, 0.3, 0.4, 30.0)
    assert c.cell.nu_c == pytest.approx(1 / 3)
    assert c.cell.eta_c == 2.67
    assert c.medium.eta_l == 0.001
    assert (c.contact.w, c.contact.h0, c.contact.E_cc) == (0.5, 0.05, 100.0)
    assert (c.contact.lambda_n, c.contact.lambda_t) == (0.05, 0.05)
    assert c.mesh.vertices == 2562 and c.mesh.rotation_seed is None
    assert c.solver.dt == 0.001
    assert c.solver.F_res == 5e-5   # Table S3's 5 pN is too loose for the warm start (solver/pcg.py)
    assert (c.ma.R_p, c.ma.R_r, c.ma.k_p, c.ma.rate) == (3.5, 0.5, 40.0, 0.025)
    assert (c.ma.lambda_n_p, c.ma.lambda_t_p) == (5.0, 0.1)
    assert c.dpa.mode == "pulloff" and c.dpa.rate == 0.25 and c.dpa.forces == []
    assert c.adhere.gap < c.contact.h0


def test_unit_strings_give_the_same_canonical_dict():
    a = config_from_dict({"medium": {"eta_l": "1 Pa*s"}, "adhere": {"steady_rate": "1e-3"},
                          "contact": {"h0": "50 nm", "w": "0.5 mN/m"}, "ma": {"rate": "25 Pa/s"}})
    b = config_from_dict({"medium": {"eta_l": 0.001}, "adhere": {"steady_rate": 0.001},
                          "contact": {"h0": 0.05, "w": 0.5}, "ma": {"rate": 0.025}})
    assert canonical_dict(a) == canonical_dict(b) == canonical_dict(Config())
    assert json.dumps(canonical_dict(a)) == json.dumps(canonical_dict(Config()))
    assert list(canonical_dict(a)) == sorted(canonical_dict(a))


# ----------------------------------------------------------------------------- errors


@pytest.mark.parametrize("data, words", [
    ({"cell": {"gama": 0.4}}, ["config error: cell.gama: unknown key; did you mean 'gamma'?", "(cell keys: R, E_c,"]),
    ({"cel": {}}, ["cel: unknown section; did you mean 'cell'?"]),
    ({"cell": {"e_c": 1}}, ["did you mean 'E_c'?"]),
    ({"cell": {"E_c": -5}}, ["cell.E_c: got -5; expected a pressure in kPa > 0"]),
    ({"cell": {"E_c": "-5000 Pa"}}, ["cell.E_c: got '-5000 Pa' (= -5 kPa); expected a pressure in kPa > 0"]),
    ({"cell": {"E_c": "3 m"}}, ["cell.E_c: '3 m' is a length; expected a pressure in kPa"]),
    ({"cell": {"nu_c": 0.5}}, ["cell.nu_c: got 0.5; expected a dimensionless number < 0.5"]),
    ({"mesh": {"vertices": 1000}}, ["mesh.vertices: got 1000; expected one of 642, 2562, 10242, 40962"]),
    ({"mesh": {"vertices": "many"}}, ["mesh.vertices: got 'many'; expected an integer"]),
    ({"solver": {"max_cg_iter": 0}}, ["solver.max_cg_iter: got 0; expected an integer > 0"]),
    ({"solver": {"wall_timeout": "1 m"}}, ["solver.wall_timeout: '1 m' is a length; expected a time in s"]),
    ({"dpa": {"mode": "pull"}}, ["dpa.mode: got 'pull'; expected 'pulloff' or 'contact-radius'"]),
    ({"dpa": {"forces": [1, "2 m"]}}, ["dpa.forces.1: '2 m' is a length; expected a force in nN"]),
    ({"dpa": {"mode": "contact-radius"}}, ["dpa.forces is empty"]),
    ({"cell": 5}, ["cell: got 5; expected a mapping"]),
    ({"ma": {"R_p": 7}}, ["ma.R_p = 7 µm must be smaller than cell.R = 6 µm"]),
    ({"adhere": {"gap": "60 nm"}}, ["adhere.gap = 0.06 µm must be smaller than contact.h0 = 0.05 µm"]),
    ({"contact": {"model": "spheres"}}, ["contact.model: got 'spheres'; expected 'local' or 'sphere'"]),
    ({"contact": {"h0": "7 um"}}, ["contact.h0 = 7 µm must be smaller than cell.R = 6 µm"]),
    ({"contact": {"h0_edge": -1}}, ["contact.h0_edge: got -1; expected a dimensionless number >= 0"]),
    ({"cell": {"E_c": float("inf")}}, ["cell.E_c: got inf, which is not a finite number", "kPa"]),
    ({"cell": {"gamma": "nan"}}, ["cell.gamma: got 'nan', which is not a finite number", "nN/µm"]),
    ({"mesh": {"tangential_stiffness": -0.1}}, ["mesh.tangential_stiffness", ">= 0"]),
    ({"solver": {"scheme": "rk4"}}, ["solver.scheme: got 'rk4'; expected 'explicit' or 'implicit'"]),
    ({"solver": {"dx_tol": 0}}, ["solver.dx_tol: got 0; expected a length in µm > 0"]),
    ({"solver": {"adaptive": True, "dt_min": "10 ms", "dt_max": "5 ms"}},
     ["solver.dt_min = 10 ms must not exceed solver.dt_max = 5 ms"]),
])
def test_config_errors_are_one_clear_line(data, words):
    with pytest.raises(ConfigError) as err:
        config_from_dict(data)
    msg = str(err.value)
    assert msg.startswith("config error: ")
    assert "\n" not in msg
    for w in words:
        assert w in msg, msg


def test_config_error_attributes():
    with pytest.raises(ConfigError) as err:
        config_from_dict({"cell": {"E_c": -5}})
    assert err.value.field == "cell.E_c" and err.value.value == -5
    with pytest.raises(ConfigError) as err:
        config_from_dict({"ma": {"R_p": 7}})
    assert err.value.field == "ma.R_p" and err.value.value == 7


# ----------------------------------------------------------------------------- overrides, loading


def test_apply_overrides_nests_and_parses_yaml_scalars():
    base = {"cell": {"R": 6}}
    out = apply_overrides(base, ["cell.gamma=0.4", "ma.rate=25 Pa/s", "mesh.rotation_seed=null",
                                 "dpa.forces=[0, 1, 2]", "a.b.c=x"])
    assert base == {"cell": {"R": 6}}  # input untouched
    assert out["cell"] == {"R": 6, "gamma": 0.4}
    assert out["ma"] == {"rate": "25 Pa/s"}
    assert out["mesh"] == {"rotation_seed": None}
    assert out["dpa"] == {"forces": [0, 1, 2]}
    assert out["a"] == {"b": {"c": "x"}}


@pytest.mark.parametrize("bad", ["cell.gamma", "=3", "cell..R=1"])
def test_bad_override_syntax(bad):
    with pytest.raises(ConfigError, match="expected KEY=VALUE"):
        apply_overrides({}, [bad])


def test_load_config_file_then_overrides(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("cell:\n  gamma: 0.2\n  E_c: 20 kPa\nma:\n  rate: 25 Pa/s\n")
    c = load_config(p, ["cell.gamma=0.3", "dpa.forces=0,1,2 nN", "cell.nu_c=1/3"])
    assert c.cell.gamma == 0.3 and c.cell.E_c == 20.0 and c.ma.rate == 0.025
    assert c.dpa.forces == [0.0, 1.0, 2.0]
    assert c.cell.nu_c == 1 / 3
    assert c.cell.R == 6.0  # default kept


def test_load_config_file_errors(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_config(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("cell:\n  R: [1, 2\n")
    with pytest.raises(ConfigError, match=r"invalid YAML") as err:
        load_config(bad)
    assert "line" in str(err.value) and "\n" not in str(err.value)
    lst = tmp_path / "list.yaml"
    lst.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="expected a mapping"):
        load_config(lst)
    empty = tmp_path / "empty.yaml"
    empty.write_text("# nothing\n")
    assert load_config(empty) == Config()


def test_override_helper():
    c = C.override(Config(), {"cell.E_c": "20 kPa"})
    assert c.cell.E_c == 20.0
    assert C.override(c, ["cell.t_c=0.5"]).cell.t_c == 0.5


def test_dump_yaml_round_trips_with_unit_comments(tmp_path):
    c = load_config(overrides=["cell.gamma=0.7", "relax.v_tol=1e-5", "dpa.forces=[1, 2.5]",
                               "solver.wall_timeout=30"])
    text = dump_yaml(c)
    assert "# [kPa]" in text and "# [µm]" in text and "# [kPa·s/µm]" in text
    p = tmp_path / "resolved.yaml"
    p.write_text(text, encoding="utf-8")
    assert canonical_dict(load_config(p)) == canonical_dict(c)
    assert yaml.safe_load(text)["relax"]["v_tol"] == 1e-5  # a YAML float, not a string


def test_markdown_table_lists_every_key_and_is_in_the_docs(repo_root):
    table = markdown_table()
    for key in field_units():
        assert f"`{key}`" in table
    doc = (repo_root / "docs" / "config.md").read_text(encoding="utf-8")
    assert table in doc, "docs/config.md table is stale: python -m cellshell.config --update-docs docs/config.md"


# ----------------------------------------------------------------------------- shipped configs

_CONFIGS = sorted((Path(__file__).resolve().parents[1] / "configs").glob("*.yaml"))


# keys a quick variant may sample more coarsely than its full config
SAMPLING_KEYS = [("compress", "forces"), ("compress", "rotations"), ("tweezers", "forces"),
                 ("tweezers", "rotations"), ("tweezers", "calibrate"),    # quick: uncalibrated, a fixed w_cb
                 ("tweezers", "w_cb"),                                     # near the calibration's result
                 ("dpa", "forces")]


def _is_sweep_file(data: dict) -> bool:
    return any(k in data for k in ("axes", "samples", "experiment", "base"))


def test_configs_folder_has_the_paper_set_ups(configs_dir):
    names = {p.stem for p in configs_dir.glob("*.yaml")}
    for stem in ("relax", "ma", "dpa", "dpa_fig3", "adhere", "compress", "spread", "tweezers"):
        assert {stem, f"{stem}_quick"} <= names


@pytest.mark.parametrize("path", _CONFIGS, ids=[p.name for p in _CONFIGS])
def test_every_config_file_validates(path):
    data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    if _is_sweep_file(data):
        sweep = pytest.importorskip("cellshell.sweep.config")
        s = sweep.load_sweep(path)
        if s.base_path is not None:
            load_config(s.base_path)
        return
    cfg = load_config(path)
    if path.stem.endswith("_quick"):
        full = path.with_name(path.stem.removesuffix("_quick") + ".yaml")
        full_cfg = canonical_dict(load_config(full))
        quick = canonical_dict(cfg)
        assert quick["mesh"]["vertices"] == 642
        quick["mesh"].pop("vertices"), full_cfg["mesh"].pop("vertices")
        for section, key in SAMPLING_KEYS:       # how many loads and orientations: not physics
            quick[section].pop(key), full_cfg[section].pop(key)
        assert quick == full_cfg, "a quick variant must keep the physics of its full config"


def test_config_values_follow_the_tables(configs_dir):
    ma = load_config(configs_dir / "ma.yaml")
    assert (ma.cell.eta_c, ma.cell.K, ma.medium.eta_l) == (0.5, 25.0, 0.005)
    assert (ma.solver.dt, ma.solver.F_res, ma.ma.rate, ma.ma.k_p) == (0.00075, 0.001, 0.025, 40.0)
    fig3 = load_config(configs_dir / "dpa_fig3.yaml")
    assert (fig3.cell.E_c, fig3.contact.E_cc, fig3.cell.R, fig3.contact.w) == (30.0, 30.0, 10.0, 0.25)
    assert (fig3.solver.dt, fig3.cell.gamma) == (0.0005, 0.0)
    dpa = load_config(configs_dir / "dpa.yaml")
    assert canonical_dict(dpa)["contact"] == canonical_dict(Config())["contact"]
    tw = load_config(configs_dir / "tweezers.yaml")       # Table S4
    assert (tw.cell.R, tw.tweezers.L, tw.tweezers.R_b, tw.tweezers.w_c, tw.solver.dt) == (7.0, 10.0, 1.8, 0.8, 0.002)
    assert (tw.tweezers.lambda_n_s, tw.tweezers.lambda_t_s, tw.tweezers.lambda_n_b, tw.tweezers.lambda_t_b) == \
        (0.15, 0.15, 0.2, 0.2)
    assert (tw.tweezers.w_cb, tw.tweezers.a_c, tw.tweezers.rotations) == (0.517, 1.59, 5)
