"""Manipulator kinematics (ch. 3.5): table 3.2 link lengths, inverse kinematics against the limb
equations 3.33 written here, forward kinematics round trips, the flat pose and its mirror, and
the mobility of eq 3.30 against the rank of a numeric constraint Jacobian."""
from __future__ import annotations

import math

import numpy as np
import pytest

from ligafab.fmus import manipulator as mp

UM = 1e-6
MECH = mp.Mechanism.table_3_2()


def limb_point(mech, phi, t1, t2, P):
    """Eq 3.33: the platform centre computed from limb (phi) coordinates."""
    b, c, d, e, f, a = mech.b, mech.c, mech.d, mech.e, mech.f, mech.a
    r = -b - (c + e + d * np.cos(t2)) * np.cos(t1) - f + P
    X = r * np.cos(phi) + d * np.sin(t2) * np.sin(phi)
    Y = r * np.sin(phi) - d * np.sin(t2) * np.cos(phi)
    Z = a + (c + e + d * np.cos(t2)) * np.sin(t1)
    return np.stack([X, Y, Z], axis=-1)


def random_workspace_points(n, seed=1, lim=None):
    lim = lim or mp.Limits.fig("4.9")
    pi, pts = mp.workspace(MECH, 200_000, seed=seed, limits=lim, box="tight", max_points=n)
    assert len(pts) == n
    return pts


def test_table_3_2_link_lengths():
    """Eqs 3.37-3.41 with gamma = 0.85 give table 3.2's b, c = e, d, f and P0 = 3085.5 um."""
    assert MECH.b == pytest.approx(63.75 * UM, rel=1e-12)
    assert MECH.c == pytest.approx(588.75 * UM, rel=1e-12)
    assert MECH.e == pytest.approx(588.75 * UM, rel=1e-12)
    assert MECH.d == pytest.approx(1275 * UM, rel=1e-12)
    assert MECH.f == pytest.approx(569.25 * UM, rel=1e-12)
    assert MECH.P0 == pytest.approx(3085.5 * UM, rel=1e-12)
    assert MECH.b + MECH.c + MECH.d + MECH.e + MECH.f == pytest.approx(MECH.P0, rel=1e-12)


def test_ik_satisfies_every_limb_equation():
    Q = random_workspace_points(2000)
    ik = mp.inverse_kinematics(MECH, Q)
    assert ik.reachable.all()
    phis = (MECH.phi1, MECH.phi2, MECH.phi3)
    for i in range(3):
        Qi = limb_point(MECH, phis[i], ik.theta1[:, i], ik.theta2[:, i], ik.P[:, i])
        assert np.abs(Qi - Q).max() < 1e-15
    # the AA > 0, BB > 0 branch: both angles within (-90, 90) deg
    assert np.all(np.abs(ik.theta1) < math.pi / 2) and np.all(np.abs(ik.theta2) < math.pi / 2)


def test_ik_closed_form_on_the_axis():
    """On the Z axis theta2 = 0 and sin(theta1) = (Z - a)/(c + e + d) for every limb."""
    Z = np.linspace(40, 2000, 50) * UM
    Q = np.column_stack([np.zeros_like(Z), np.zeros_like(Z), Z])
    ik = mp.inverse_kinematics(MECH, Q)
    L = MECH.c + MECH.e + MECH.d
    t1 = np.arcsin((Z - MECH.a) / L)
    assert np.allclose(ik.theta1, t1[:, None], rtol=0, atol=1e-14)
    assert np.allclose(ik.theta2, 0, atol=1e-15)
    assert np.allclose(ik.P, (MECH.b + MECH.f + L * np.cos(t1))[:, None], rtol=0, atol=1e-17)


def test_fk_round_trips():
    Q = random_workspace_points(3000, seed=7)
    ik = mp.inverse_kinematics(MECH, Q)
    Qb, ok = mp.forward_kinematics(MECH, ik.P)
    assert ok.all()
    assert np.abs(Qb - Q).max() < 2e-12
    # and from slider space: random slider triples around the flat pose
    rng = np.random.default_rng(3)
    P = MECH.P0 - rng.uniform(0, 600 * UM, size=(3000, 3))
    Q2, ok2 = mp.forward_kinematics(MECH, P)
    assert ok2.mean() > 0.5
    P2 = mp.inverse_kinematics(MECH, Q2[ok2]).P
    assert np.abs(P2 - P[ok2]).max() < 1e-15
    assert np.all(Q2[ok2, 2] >= MECH.a)


def test_fk_finds_a_pose_for_every_reachable_slider_triple():
    """Far outside the joint limits too: every slider triple that comes from a reachable point
    (Z >= a, anywhere in the fig 4.5 prism) gets a pose whose inverse kinematics gives the same
    sliders back (it may be another assembly mode of the mechanism)."""
    rng = np.random.default_rng(21)
    Q = rng.uniform([-MECH.P0, -MECH.P0, MECH.a], [MECH.P0, MECH.P0, MECH.P0], size=(200_000, 3))
    Q = Q[mp.inverse_kinematics(MECH, Q).reachable]
    assert len(Q) > 10_000
    P = mp.inverse_kinematics(MECH, Q).P
    Qb, ok = mp.forward_kinematics(MECH, P)
    assert ok.all()
    back = mp.inverse_kinematics(MECH, Qb)
    assert back.reachable.all()
    assert np.abs(back.P - P).max() < 1e-15
    assert np.all(Qb[:, 2] >= MECH.a)


def test_fk_flat_pose_and_mirror_solution():
    Q, ok = mp.forward_kinematics(MECH, [MECH.P0] * 3)
    assert ok.all()
    assert np.abs(Q[0, :2]).max() < 1e-15
    assert Q[0, 2] == pytest.approx(MECH.a, abs=1e-8)   # sqrt-conditioned at the flat pose
    # a point below the slider plane has the mirror (X, Y, 2a - Z): FK picks Z >= a
    below = np.array([[50 * UM, -30 * UM, MECH.a - 150 * UM]])
    P = mp.inverse_kinematics(MECH, below).P
    Qm, ok = mp.forward_kinematics(MECH, P)
    assert ok.all()
    assert np.allclose(Qm, [[50 * UM, -30 * UM, MECH.a + 150 * UM]], rtol=0, atol=1e-15)


def test_unreachable_points_and_sliders():
    ik = mp.inverse_kinematics(MECH, [[0, 0, 3 * MECH.P0], [2 * MECH.P0, 0, 0.001]])
    assert not ik.reachable.any() and np.isnan(ik.P).all()
    Q, ok = mp.forward_kinematics(MECH, [[MECH.P0 + 100 * UM] * 3])   # limbs too short
    assert not ok[0] and np.isnan(Q).all()


def constraints(mech, q):
    """Eqs 3.44-3.47: the six loop-closure constraints, q = (theta1^1..3, theta2^1..3, P1..3)."""
    phis = (mech.phi1, mech.phi2, mech.phi3)
    pts = [limb_point(mech, phis[i], q[i], q[3 + i], q[6 + i]) for i in range(3)]
    return np.array([pts[0][0] - pts[1][0], pts[1][0] - pts[2][0],
                     pts[0][1] - pts[1][1], pts[1][1] - pts[2][1],
                     pts[0][2] - pts[1][2], pts[1][2] - pts[2][2]])


def numeric_jacobian(fun, x, h):
    cols = []
    for j in range(len(x)):
        dx = np.zeros_like(x)
        dx[j] = h[j]
        cols.append((fun(x + dx) - fun(x - dx)) / (2 * h[j]))
    return np.column_stack(cols)


def test_gruebler_mobility_equals_numeric_jacobian_rank():
    """Eq 3.30 with n_L = 14, j_n = 15, c_i = 5 gives 3; the constraint Jacobian of the nine
    generalized coordinates has rank 6 away from the flat pose: 9 - 6 = 3."""
    dof = 6 * (14 - 1) - 15 * 5
    assert dof == 3
    Q = random_workspace_points(20, seed=11)
    ik = mp.inverse_kinematics(MECH, Q)
    h = np.array([1e-6] * 6 + [1e-9] * 3)
    for k in range(len(Q)):
        q = np.concatenate([ik.theta1[k], ik.theta2[k], ik.P[k]])
        assert np.abs(constraints(MECH, q)).max() < 1e-15
        A = numeric_jacobian(lambda x: constraints(MECH, x), q, h)
        s = np.linalg.svd(A / MECH.d, compute_uv=False)   # dimensionless scale
        rank = int(np.sum(s > 1e-8 * s[0]))
        assert 9 - rank == dof
        # the sliders determine the platform: the part of the joint angles is regular
        s6 = np.linalg.svd(A[:, :6] / MECH.d, compute_uv=False)
        assert s6[-1] > 1e-6 * s6[0]
        # forward kinematics Jacobian dQ/dP is regular (rank 3) too
        J = numeric_jacobian(lambda P: mp.forward_kinematics(MECH, P)[0][0], ik.P[k], [1e-9] * 3)
        assert np.linalg.matrix_rank(J, tol=1e-6 * np.abs(J).max()) == 3


def test_flat_pose_is_singular():
    """At the flat pose the joint-angle part of the constraint Jacobian loses rank: with the
    sliders fixed the platform can still move (Z) to first order."""
    q = np.concatenate([np.zeros(6), [MECH.P0] * 3])
    A = numeric_jacobian(lambda x: constraints(MECH, x), q, np.array([1e-6] * 6 + [1e-9] * 3))
    s6 = np.linalg.svd(A[:, :6] / MECH.d, compute_uv=False)
    assert s6[-1] < 1e-9 * s6[0]


def test_gamma_outside_the_dissertation_range_warns():
    from ligafab.fmus._native import ModelWarning

    with pytest.warns(ModelWarning, match="gamma"):
        ik = mp.inverse_kinematics(mp.Mechanism(gamma=0.9), [[0, 0, 1e-4]])
    assert ik.reachable.all()


def test_bad_arguments_raise_value_error_naming_them():
    with pytest.raises(ValueError, match="points"):
        mp.inverse_kinematics(MECH, np.zeros((4, 2)))
    with pytest.raises(ValueError, match="points"):
        mp.inverse_kinematics(MECH, [[0, 0, math.nan]])
    with pytest.raises(ValueError, match="P"):
        mp.forward_kinematics(MECH, [[1e-3, math.inf, 1e-3]])
    with pytest.raises(ValueError, match="mech"):
        mp.inverse_kinematics("table 3.2", [[0, 0, 1e-4]])
    with pytest.raises(ValueError, match="L1"):
        mp.inverse_kinematics(mp.Mechanism(L1=-1e-6), [[0, 0, 1e-4]])
    with pytest.raises(ValueError, match="gamma"):
        mp.forward_kinematics(mp.Mechanism(gamma=0.0), [[3e-3] * 3])
    with pytest.raises(ValueError, match="points"):
        mp.inverse_kinematics(MECH, [["0", "x", "1e-4"]])
    assert mp.inverse_kinematics(MECH, np.empty((0, 3))).P.shape == (0, 3)
    with pytest.raises(ValueError, match="mech.E"):
        mp.inverse_kinematics(mp.Mechanism(E="195 GPa"), [[0, 0, 1e-4]])
    with pytest.raises(ValueError, match="limits.s_max"):
        mp.limit_flags(MECH, [[0, 0, 1e-4]], mp.Limits(s_max=None))
    with pytest.raises(ValueError, match="phi"):
        mp.forward_kinematics(mp.Mechanism(phi3=mp.Mechanism().phi1), [[3e-3] * 3])
