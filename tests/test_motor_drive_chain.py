"""Drive -> actuator -> LinearMotor along the 3.6.2 trajectory with the manipulator's required
slider forces as the load: the slider follows the inverse kinematics.

The actuator is a V-beam-like quasi-static characteristic, d_free = 70 um (I / 0.485 A)^2 and
F_blocked = 390 N/m d_free (the ch. 4.3 beam's free displacement at 0.485 A and its thermal
stiffness), so the drive runs with exponent 2 (triangular Joule power). Levels from the geometry:
first contact half way down a flank (the other set seated), the root under the largest load lag
plus 1 um."""
import math

import numpy as np
import pytest

from ligafab.fmus import drive as dr
from ligafab.fmus import manipulator as mp
from ligafab.fmus import motor as lm

UM = 1e-6
TH = math.radians(30)
T = 20 * UM
H = T / math.tan(TH)
K, D_REF, I_REF, GAP = 390.0, 70 * UM, 0.485, 2 * UM


@pytest.fixture(scope="module")
def path():
    t, Q, Qd, Qdd = mp.trajectory_3_6_2(dt=1e-3)
    return t, mp.slider_forces(mp.Mechanism(), t, Q, Qd, Qdd)


@pytest.mark.parametrize("limb", [1, 2, 3])
def test_slider_follows_the_ik_under_the_mechanism_load(path, limb):
    t, F = path
    load = F[:, limb - 1]
    r_f, _ = lm.wedge_ratios(TH, 0.53)
    lag = load.max() / (2 * r_f * K)                  # yoke lag carrying the load, eq 3.25
    margin = 1 * UM
    I_m = I_REF * math.sqrt((GAP + H + lag + margin) / D_REF)
    I_c = I_REF * math.sqrt((GAP + H / 2) / D_REF)
    sig = dr.signals(dr.DriveParams(limb=limb, I_m=I_m, I_c=I_c, exponent=2.0), t)
    params = lm.MotorParams(gap=GAP, k_beam=0.0, x0=sig.x_cmd[0], x_min=-1e-3)
    run = lm.simulate_drive(params, t, sig.I, load, I_ref=I_REF, d_ref=D_REF, F_ref=K * D_REF,
                            law=2.0)
    err = run.x - sig.x_cmd
    # at each seat instant (a whole or half number of teeth) a set is in its root: exact up to
    # the travel within one sample
    seat = np.abs(sig.psi * 2 - np.round(sig.psi * 2)) * T / 2 <= np.abs(sig.v_cmd) * 1e-3 + 1e-12
    assert seat.sum() > 10
    assert np.abs(err[seat]).max() <= np.abs(sig.v_cmd).max() * 1e-3 + 1e-9
    # in between, within the yoke lag plus margin along the flank
    assert np.abs(err).max() <= (lag + margin) * math.tan(TH)
    assert abs(err[-1]) <= (lag + margin) * math.tan(TH)
    # hand-overs under load give short stalls (the incoming set builds force while the command
    # moves on, longest near the segment ends where it moves slowly); none remains at the end
    assert run.stall.mean() < 0.1
    assert not run.stall[-100:].any()
