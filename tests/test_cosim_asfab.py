"""As-fabricated parameters: thickness from the plan, gap from the sacrificial layer, sources."""
import math

import pytest

from ligafab.cosim.asfab import as_fabricated
from ligafab.errors import LigafabError

um = 1e-6
deg = math.pi / 180


def _process(removes_oxide=False, layers=(("L1", 10), ("L2", 20), ("L3", 5), ("L4", 20))):
    return {"name": "test-stack", "removes_oxide": removes_oxide,
            "substrate": {"oxide": {"thickness": 2 * um}},
            "layers": [{"name": n, "nickel_thickness": t * um} for n, t in layers]}


def _design(**extra):
    d = {
        "name": "t",
        "actuator": {"layer": "L2", "beam_length": 3300 * um, "beam_width": 10 * um, "beta": 3 * deg,
                     "n_pairs": 1, "drive_current": 0.485},
        "motor": {"tooth_angle": 30 * deg, "tooth_travel": 20 * um, "friction": 0.53,
                  "engagement_gap": 5 * um, "travel": 4.1e-3, "slider_length": 5.5e-3},
        "mechanism": {"L1": 425 * um, "L2": 1500 * um, "L3": 425 * um, "Lg": 115 * um, "Lh": 505.5 * um,
                      "a": 30 * um, "b": 63.75 * um, "c": 588.75 * um, "d": 1275 * um, "e": 588.75 * um,
                      "f": 569.25 * um, "gamma": 0.85, "K_theta": 2.65, "E": 195e9, "I": 2500 * um ** 4,
                      "m_p": 0.10776e-6, "m_c": 0.029783e-6, "m_s": 0.18001e-6, "g": 9.8,
                      "phi": [90 * deg, 210 * deg, 330 * deg],
                      "joints": {"out_of_plane": {"layer": "L3", "width": 240 * um}}},
        "trajectory": {"waypoints": [[0, 0, 200 * um], [0, 0, 500 * um]], "durations": [3.0],
                       "acceleration": 300 * um},
    }
    d.update(extra)
    return d


def test_four_layer_stack_thickness_and_gap():
    af = as_fabricated(_design(), process=_process())
    ta = af.parameters["ThermalActuator"]
    assert ta["h"] == pytest.approx(20 * um)       # layer L2 nickel after CMP, not the 40 um sized
    assert ta["gap"] == pytest.approx(10 * um)     # the L1 layer beneath (NOTES.md section 1)
    assert af.source_of("ThermalActuator", "h") == "process: L2 nickel_thickness"
    # table 3.2: I = w t^3 / 12 = 240 * 5^3 / 12 = 2500 um^4 for the 5 um L3 joint
    assert af.parameters["Manipulator"]["I"] == pytest.approx(2500 * um ** 4)


def test_plan_and_metrology_override():
    plan = {"layers": [{"name": "L1", "nickel_thickness": 9.5 * um},
                       {"name": "L2", "nickel_thickness": 19.0 * um}]}
    af = as_fabricated(_design(), plan=plan, process=_process())
    assert af.parameters["ThermalActuator"]["h"] == pytest.approx(19 * um)
    assert af.source_of("ThermalActuator", "h") == "plan: L2 plated thickness"
    assert af.parameters["ThermalActuator"]["gap"] == pytest.approx(9.5 * um)
    assert af.source_of("ThermalActuator", "gap") == "plan: L1 plated thickness"
    met = {"thickness": {"L2": 18.2 * um}, "width_bias": -0.6 * um}
    af = as_fabricated(_design(metrology=met), plan=plan, process=_process())
    assert af.parameters["ThermalActuator"]["h"] == pytest.approx(18.2 * um)
    assert af.source_of("ThermalActuator", "h") == "metrology"
    assert af.parameters["ThermalActuator"]["w"] == pytest.approx(9.4 * um)


def test_one_layer_process_uses_the_oxide_gap():
    design = _design()
    design["actuator"] = dict(design["actuator"], layer="L1")
    design["mechanism"]["joints"] = {}
    af = as_fabricated(design, process=_process(True, (("L1", 40),)))
    assert af.parameters["ThermalActuator"]["gap"] == pytest.approx(2 * um)
    assert af.parameters["ThermalActuator"]["h"] == pytest.approx(40 * um)
    assert "oxide" in af.source_of("ThermalActuator", "gap")


def test_read_back_geometry_wins_and_b_to_f_follow_eqs_3_37_to_3_41():
    geo = {"beam_length": 2990 * um, "beam_width": 10.1 * um, "beta": 3 * deg, "n_pairs": 2,
           "L1": 425 * um, "L2": 1500 * um, "L3": 425 * um, "Lg": 115 * um, "Lh": 505.5 * um}
    af = as_fabricated(_design(), geometry=geo, process=_process())
    assert af.parameters["ThermalActuator"]["L"] == pytest.approx(2990 * um)
    assert af.source_of("ThermalActuator", "L") == "masks: read-back"
    mp = af.parameters["Manipulator"]
    # table 3.2 values
    for key, val in {"b": 63.75, "c": 588.75, "d": 1275, "e": 588.75, "f": 569.25}.items():
        assert mp[key] == pytest.approx(val * um)


def test_inconsistent_design_is_an_error():
    design = _design()
    design["mechanism"]["c"] = 600 * um
    with pytest.raises(LigafabError, match="mechanism.c"):
        as_fabricated(design, process=_process())
    design = _design()
    design["trajectory"]["durations"] = [1.0, 2.0]
    with pytest.raises(LigafabError, match="durations"):
        as_fabricated(design, process=_process())


def test_shipped_default_design_with_the_real_loader():
    from ligafab.cosim.asfab import as_fabricated_parameters, declared_parameters
    from ligafab.process.recipes import default_design_path, load_design
    design = load_design(default_design_path())
    af = as_fabricated(design)
    ta = af.parameters["ThermalActuator"]
    # uv-liga-4layer: L2 plates 20 um, the L1 layer beneath is 10 um
    assert ta["h"] == pytest.approx(20 * um) and ta["gap"] == pytest.approx(10 * um)
    assert ta["L"] == pytest.approx(design.actuator.beam_length)
    params = as_fabricated_parameters(design)
    declared = declared_parameters()
    for model, names in params.items():
        if model in declared:
            assert set(names) <= declared[model]
    assert params["Manipulator"]["phi2"] == pytest.approx(210 * deg)
