"""Open area: exact union area of the clear regions, against independent computations."""
from __future__ import annotations


import klayout.db as kdb
import numpy as np
import pytest

from ligafab.layout import masks, writer
from ligafab.layout.geom import Cell, shoelace
from ligafab.process.recipes import default_design_path, load_design


def test_union_area_of_overlapping_shapes_by_hand():
    # two 100x50 rectangles overlapping in a 20x50 strip, a triangle apart, a rotated copy
    c = Cell("SHAPES")
    c.rect("L1", 0, 0, 100, 50)
    c.rect("L1", 80, 0, 180, 50)
    tri = np.array([[300.0, 0.0], [400.0, 0.0], [300.0, 60.0]])
    c.add("L1", tri)
    top = Cell("TOP")
    top.place(c)
    top.place(c, (0.0, 1000.0), rotation=np.radians(33))
    lib = writer.to_library(top, {"L1": (1, 0)})
    area, dens, edges = writer.area_and_density(writer.merged(lib, 1, 0), 2000.0, 1000.0)
    by_hand = 2 * (100 * 50 + 100 * 50 - 20 * 50 + 0.5 * 100 * 60)
    assert shoelace(tri) == pytest.approx(3000.0)
    # the rotated copy snaps to the 1 nm grid: at most perimeter x 1 nm of area moves
    perimeter = 2 * (2 * (180 + 50) + 100 + 60 + float(np.hypot(100, 60)))
    assert area == pytest.approx(by_hand, abs=perimeter * 1e-3)
    tiles = np.outer(np.diff(edges), np.diff(edges))
    assert float((dens * tiles).sum()) == pytest.approx(area, rel=1e-5)     # cuts snap to 1 nm


@pytest.fixture(scope="module")
def default_set(tmp_path_factory):
    out = tmp_path_factory.mktemp("area") / "m"
    manifest = masks.write_mask_set(load_design(default_design_path()), out, run_drc=False)
    return out, manifest


def test_manifest_open_area_equals_klayout_merged_area(default_set):
    out, manifest = default_set
    layout = kdb.Layout()
    layout.read(str(out / manifest["combined"]["file"]))
    top = layout.top_cell()
    for m in manifest["masks"]:
        li = layout.find_layer(m["gds_layer"], m["gds_datatype"])
        region = kdb.Region(top.begin_shapes_rec(li)).merged()
        ref = region.area() * (layout.dbu * 1e-6) ** 2
        assert m["open_area_m2"] == pytest.approx(ref, rel=1e-6), m["name"]
        # the per-mask file carries the same clear area
        single = kdb.Layout()
        single.read(str(out / m["file"]))
        r1 = kdb.Region(single.top_cell().begin_shapes_rec(single.find_layer(m["gds_layer"], 0)))
        assert r1.merged().area() == region.area()


def test_density_map_adds_up_to_the_open_area(default_set):
    _, manifest = default_set
    for m in manifest["masks"]:
        d = m["density"]
        total = float(np.sum(d["map"])) * d["tile_m"] ** 2          # whole 1 mm tiles on this die
        assert total == pytest.approx(m["open_area_m2"], rel=1e-3)
        assert d["mean"] * manifest["die_size_m"] ** 2 == pytest.approx(m["open_area_m2"], rel=1e-5)
