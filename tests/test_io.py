"""VTK time series for ParaView and Parquet tables with unit metadata."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pandas as pd
import pytest

from cellshell.io import VTKSeries, read_parquet_units, read_pvd, write_json, write_parquet


def _tetra():
    x = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    faces = np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]])
    return x, faces


def test_vtk_series_frames_and_pvd(tmp_path):
    x, faces = _tetra()
    times = [0.0, 0.25, 1.5]
    with VTKSeries(tmp_path / "vtk", "cell") as series:
        paths = [series.write(t, x + t, faces, point_data={"force": np.full((4, 3), t), "id": np.arange(4)},
                              cell_data={"area": np.arange(4.0)}) for t in times]
    assert [p.name for p in paths] == ["cell_000000.vtu", "cell_000001.vtu", "cell_000002.vtu"]
    for t, p in zip(times, paths):
        assert p.is_file()
        m = meshio.read(p)
        np.testing.assert_allclose(m.points, x + t)
        np.testing.assert_array_equal(m.cells_dict["triangle"], faces)
        np.testing.assert_allclose(m.point_data["force"], np.full((4, 3), t))
        np.testing.assert_allclose(m.cell_data["area"][0], np.arange(4.0))
    pvd = tmp_path / "vtk" / "cell.pvd"
    root = ET.parse(pvd).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    sets = root.findall("./Collection/DataSet")
    assert [float(d.get("timestep")) for d in sets] == times
    assert [d.get("file") for d in sets] == [p.name for p in paths]  # relative names
    assert read_pvd(pvd) == [(t, p) for t, p in zip(times, paths)]
    assert not list((tmp_path / "vtk").glob("*.tmp*"))


def test_pvd_is_valid_before_close(tmp_path):
    x, faces = _tetra()
    series = VTKSeries(tmp_path, "doublet")
    series.write(0.1, x, faces)
    assert [t for t, _ in read_pvd(tmp_path / "doublet.pvd")] == [0.1]
    assert series.close() == tmp_path / "doublet.pvd"


def test_vtk_series_rejects_bad_shapes(tmp_path):
    x, faces = _tetra()
    series = VTKSeries(tmp_path, "c")
    with pytest.raises(ValueError, match=r"x must have shape \(N, 3\)"):
        series.write(0.0, x[:, :2], faces)
    with pytest.raises(ValueError, match=r"faces must have shape \(F, 3\)"):
        series.write(0.0, x, faces[:, :2])
    with pytest.raises(ValueError, match="'p' has shape"):
        series.write(0.0, x, faces, point_data={"p": np.zeros(3)})


def test_parquet_records_units(tmp_path):
    import pyarrow.parquet as pq

    df = pd.DataFrame({"dP": [0.0, 0.1], "L_p": [0.0, 1.2], "status": ["ok", "ok"]})
    p = write_parquet(df, tmp_path / "sub" / "curve.parquet", {"dP": "kPa", "L_p": "um"}, {"experiment": "ma"})
    pd.testing.assert_frame_equal(pd.read_parquet(p), df)
    assert read_parquet_units(p) == {"dP": "kPa", "L_p": "um", "status": ""}
    schema = pq.read_schema(p)
    assert schema.field("dP").metadata[b"unit"] == b"kPa"
    assert schema.metadata[b"experiment"] == b'"ma"'


def test_write_json(tmp_path):
    import json

    obj = {"status": "ok", "P_c": 0.25, "L_p": None, "steps": 12}
    p = write_json(obj, tmp_path / "summary.json")
    assert json.loads(p.read_text()) == obj
    with pytest.raises(ValueError):                      # never invalid JSON (NaN is not JSON)
        write_json({"P_c": float("nan")}, tmp_path / "nan.json")
    assert not (tmp_path / "nan.json").exists()
