"""Designs that cannot be drawn stop with InputError naming the field and the limit."""
from __future__ import annotations

import pytest

from ligafab.errors import InputError
from ligafab.layout import masks
from ligafab.process.recipes import default_design_path, load_design

TEXT = default_design_path().read_text()


def _design(tmp_path, old, new):
    assert old in TEXT, old
    path = tmp_path / "designs" / "d.yaml"
    path.parent.mkdir(exist_ok=True)
    path.write_text(TEXT.replace(old, new))
    return load_design(path)


CASES = [
    # beam wider than its pitch allows (60 um pitch, 10 um space)
    ("  beam_width: 10.1 um", "  beam_width: 55 um", "actuator.beam_width", "pair_pitch"),
    # a feature under the minimum width (10 um + drawing margin)
    ("  beam_width: 10.1 um", "  beam_width: 10 um", "actuator.beam_width", "10.01 um"),
    ("width: 11.4 um", "width: 8 um", "mechanism.joints.in_plane.width", "10.01 um"),
    ("  tip_flat: 12 um", "  tip_flat: 0 um", "motor.tip_flat", "minimum width"),
    # teeth that overlap: deeper than the slider can carry on both edges
    ("  tooth_angle: 30 deg", "  tooth_angle: 12 deg", "motor.slider_width", "tooth depth"),
    ("  tooth_travel: 20 um", "  tooth_travel: 0.001 um", "motor.tooth_travel", "> 0"),
    # limbs that collide, and a die too small for the arms
    ("  phi: [90 deg, 210 deg, 330 deg]", "  phi: [90 deg, 120 deg, 330 deg]", "mechanism.phi",
     "clearance"),
    ("  size: 52 mm", "  size: 24 mm", "die.size", "mm"),
    ("  slider_length: 17.9 mm", "  slider_length: 5.5 mm", "motor.slider_length", "um"),
    ("spacing: 60 um}", "spacing: 15 um}", "mechanism.joints.in_plane.spacing", "min_space"),
    ("  anchor: {length: 200 um, width: 150 um}", "  anchor: {length: 200 um, width: 60 um}",
     "actuator.anchor.width", ">="),
]


@pytest.mark.parametrize("old,new,field,limit", CASES, ids=[c[2] + ":" + c[1].strip() for c in CASES])
def test_undrawable_design_names_field_and_limit(tmp_path, old, new, field, limit):
    design = _design(tmp_path, old, new)
    out = tmp_path / "out"
    with pytest.raises(InputError) as err:
        masks.write_mask_set(design, out)
    assert err.value.field == field
    assert limit in (err.value.allowed or "") + str(err.value)
    assert err.value.file and err.value.file.endswith("d.yaml") and err.value.line
    assert not out.exists()                     # nothing written
    assert [p.name for p in tmp_path.iterdir()] == ["designs"]
