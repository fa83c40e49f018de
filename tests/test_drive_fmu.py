"""Drive.fmu (FMI 2.0 and 3.0) in FMPy gives the Python face's signals along the 3.6.2
trajectory, and its parameters (limb, levels, a new trajectory) take effect."""
import numpy as np
import pytest

from ligafab.fmus import drive as dr

fmpy = pytest.importorskip("fmpy")
package = pytest.importorskip("ligafab.fmus.package")

OUT = ["I_1", "I_2", "I_3", "I_4", "x_cmd", "v_cmd", "X_cmd", "Y_cmd", "Z_cmd", "direction",
       "f_drive", "psi", "duty", "phase"]


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    d = tmp_path_factory.mktemp("dr_fmu")
    return {v: package.build_fmu("Drive", d / f"Drive{v}.fmu", fmi_version=v) for v in (2, 3)}


@pytest.mark.parametrize("version", [2, 3])
def test_fmu_matches_the_python_face(fmus, version):
    from fmpy.validation import validate_fmu

    path = str(fmus[version])
    assert validate_fmu(path) == []
    start = {"limb": 2, "I_m": 0.45, "I_c": 0.15, "exponent": 1.0, "sequence": 1}
    res = fmpy.simulate_fmu(path, stop_time=7.8, step_size=5e-3, output_interval=5e-3,
                            start_values=start, output=OUT)
    sig = dr.signals(dr.DriveParams(limb=2, I_m=0.45, I_c=0.15, exponent=1.0, sequence="four_pairs"),
                     res["time"])
    got_I = np.column_stack([res[f"I_{k}"] for k in range(1, 5)])
    np.testing.assert_allclose(got_I, sig.I, rtol=0, atol=1e-12)  # time rounding
    np.testing.assert_allclose(res["x_cmd"], sig.x_cmd, rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.column_stack([res["X_cmd"], res["Y_cmd"], res["Z_cmd"]]), sig.Q,
                               atol=1e-15)
    np.testing.assert_array_equal(res["direction"], sig.direction)
    np.testing.assert_allclose(res["f_drive"], sig.f_drive, rtol=1e-7, atol=1e-9)  # IK difference quotient
    assert res["duty"][-1] == pytest.approx(0.45 / (2 * 0.30), rel=1e-12)
    assert res["phase"][-1] == pytest.approx(180.0)


def test_fmu_trajectory_parameters(fmus):
    path = str(fmus[2])
    start = {"n_waypoints": 2, "X_0": 0.0, "Y_0": 0.0, "Z_0": 200e-6, "X_1": 50e-6, "Y_1": -20e-6,
             "Z_1": 300e-6, "T_0": 2.0, "acceleration": 300e-6, "limb": 3, "sequence": 0}
    res = fmpy.simulate_fmu(path, stop_time=2.5, step_size=1e-2, output_interval=1e-2,
                            start_values=start, output=OUT)
    p = dr.DriveParams(waypoints=((0, 0, 200e-6), (50e-6, -20e-6, 300e-6)), durations=(2.0,),
                       limb=3, sequence="two_pairs")
    sig = dr.signals(p, res["time"])
    np.testing.assert_allclose(res["x_cmd"], sig.x_cmd, atol=1e-15)
    np.testing.assert_allclose(res["I_1"], sig.I[:, 0], atol=1e-12)
    assert res["Z_cmd"][-1] == pytest.approx(300e-6, abs=1e-15)
    assert res["direction"][-1] == 0


def test_fmu_refuses_bad_levels(fmus):
    with pytest.raises(Exception):
        fmpy.simulate_fmu(str(fmus[2]), stop_time=0.1, start_values={"I_m": 0.3, "I_c": 0.25})
