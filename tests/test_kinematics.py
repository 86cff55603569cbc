import numpy as np
import pytest

from armvae.data.kinematics import (
    FACTOR_NAMES,
    forward_kinematics,
    joint_angles,
    joint_basis,
    joint_positions,
)

RNG = np.random.default_rng(0)


def test_joint_inputs_start_at_a0_and_end_at_a1():
    factors = RNG.uniform(-np.pi, np.pi, size=(50, 15))
    q = joint_angles(factors, 100)  # (n, 3 joints, T)
    coeffs = factors.reshape(50, 3, 5)
    np.testing.assert_allclose(q[..., 0], coeffs[..., 0], atol=1e-12)
    np.testing.assert_allclose(q[..., -1], coeffs[..., 1], atol=1e-12)


def test_inner_terms_vanish_at_both_ends_but_not_inside():
    basis = joint_basis(101)
    np.testing.assert_allclose(basis[2:, [0, -1]], 0, atol=1e-12)
    # a2 term at phi = 1/2: (phi - 1) * phi = -1/4; a4 term: (phi^3 - 1) * phi = -7/16
    np.testing.assert_allclose(basis[2:, 50], [-0.25, -0.375, -0.4375])


def test_factor_names_are_joint_major():
    assert FACTOR_NAMES[:6] == ("q1.a0", "q1.a1", "q1.a2", "q1.a3", "q1.a4", "q2.a0")
    assert len(FACTOR_NAMES) == 15


@pytest.mark.parametrize(
    "q, lengths, expected",
    [
        ((0, 0, 0), (0.5, 0.5), (1.0, 0.0, 0.0)),  # arm stretched along +x
        ((0, np.pi / 2, 0), (0.5, 0.5), (0.0, 0.0, 1.0)),  # pointing straight up
        ((0, 0, np.pi), (0.5, 0.3), (0.2, 0.0, 0.0)),  # elbow folded back on link 1
        ((np.pi / 2, 0, 0), (0.5, 0.5), (0.0, 1.0, 0.0)),  # base panned by 90 degrees
        ((np.pi / 2, np.pi / 2, -np.pi / 2), (0.5, 0.3), (0.0, 0.3, 0.5)),  # up, then forearm level
        ((np.pi, np.pi / 4, 0), (0.5, 0.5), (-np.sqrt(0.5), 0.0, np.sqrt(0.5))),  # behind, 45 deg
    ],
)
def test_forward_kinematics_on_hand_computed_poses(q, lengths, expected):
    np.testing.assert_allclose(forward_kinematics(*q, lengths), expected, atol=1e-12)


def test_joint_positions_mark_base_elbow_and_tip():
    points = joint_positions(0.0, np.pi / 2, -np.pi / 2, (0.5, 0.3))
    np.testing.assert_allclose(points, [[0, 0, 0], [0, 0, 0.5], [0.3, 0, 0.5]], atol=1e-12)


def test_joint_positions_of_many_poses_are_those_of_each_pose():
    q = np.random.default_rng(0).uniform(-np.pi, np.pi, size=(3, 4, 2)).astype(np.float32)
    points = joint_positions(*q, (0.5, 0.3))
    assert points.shape == (4, 2, 3, 3) and points.dtype == np.float64
    for i, j in np.ndindex(4, 2):
        np.testing.assert_allclose(points[i, j], joint_positions(*q[:, i, j], (0.5, 0.3)))
