"""Property: any design the mapping accepts draws a DRC-clean die (rotated copies included)."""
from __future__ import annotations

import dataclasses
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ligafab.errors import InputError
from ligafab.layout import drc, masks, writer
from ligafab.process.recipes import default_design_path, load_design

BASE = load_design(default_design_path())
DECK = drc.load_deck()
UM = 1e-6


@settings(max_examples=6, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(n=st.integers(1, 4), beta=st.floats(2.0, 6.0), length=st.floats(1500, 3300),
       width=st.floats(10.1, 20.0), pitch=st.floats(40.0, 80.0), theta=st.floats(20.0, 45.0),
       travel=st.floats(12.0, 30.0), flat=st.floats(10.5, 15.0), folds=st.integers(1, 4),
       gap=st.floats(5.0, 15.0), trapezoid=st.booleans(), motor_travel=st.floats(1000, 4100))
def test_accepted_designs_draw_clean_dies(tmp_path, n, beta, length, width, pitch, theta, travel,
                                          flat, folds, gap, trapezoid, motor_travel):
    a, m = BASE.actuator, BASE.motor
    act = dataclasses.replace(
        a, n_pairs=n, beta=math.radians(beta), beam_length=length * UM, beam_width=width * UM,
        pair_pitch=pitch * UM, yoke=dataclasses.replace(a.yoke, width=60 * UM),
        anchor=dataclasses.replace(a.anchor, width=max(150.0, (n - 1) * 80.0 + 60.0) * UM))
    depth = travel / math.tan(math.radians(theta))
    mot = dataclasses.replace(
        m, tooth_angle=math.radians(theta), tooth_travel=travel * UM, tip_flat=flat * UM,
        support_beam=dataclasses.replace(m.support_beam, folds=folds), engagement_gap=gap * UM,
        tooth_profile="isosceles-trapezoid" if trapezoid else "right-triangle",
        travel=motor_travel * UM, slider_length=30e-3, slider_width=max(120.0, 2 * depth + 25) * UM)
    design = dataclasses.replace(BASE, actuator=act, motor=mot,
                                 die=dataclasses.replace(BASE.die, size=90e-3))
    try:
        dev, top = masks.build(design)
    except InputError as exc:
        assert exc.field and exc.allowed       # refused with the field and the limit
        return
    gds = tmp_path / "die.gds"
    writer.write_gds(writer.to_library(top, masks.layer_map(dev)), gds)
    result = drc.check(gds, dev, DECK)
    assert result.clean, result.report()[:3000]
