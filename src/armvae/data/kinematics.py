"""The 3-DoF arm of docs/method.md §1-2: polynomial joint inputs and forward kinematics.

Everything here is a pure array function, vectorised over leading axes, so the same code draws
one pose in a notebook, generates a million trajectories, and checks decoded trajectories.
"""

from collections.abc import Sequence
from typing import Any

import numpy as np

N_JOINTS = 3
N_COEFFS = 5
N_FACTORS = N_JOINTS * N_COEFFS
FACTOR_NAMES = tuple(f"q{j}.a{k}" for j in range(1, N_JOINTS + 1) for k in range(N_COEFFS))
FACTOR_RANGE = (-np.pi, np.pi)


def phase(timesteps: int) -> np.ndarray:
    """phi_t = t / (T - 1) for t = 0..T-1."""
    return np.linspace(0.0, 1.0, timesteps)


def joint_basis(timesteps: int) -> np.ndarray:
    """The five basis polynomials of q_j(phi), shape (5, T), so that q_j = a @ basis.

    Rows: 1 - phi, phi, then (phi**(k-1) - 1) * phi for k = 2..4, which vanish at both ends.
    """
    phi = phase(timesteps)
    inner = [(phi ** (k - 1) - 1.0) * phi for k in range(2, N_COEFFS)]
    return np.stack([1.0 - phi, phi, *inner])


def joint_angles(factors: np.ndarray, timesteps: int) -> np.ndarray:
    """Joint angles of trajectories from their 15 factors: (..., 15) -> (..., 3 joints, T).

    Joint-major like the factors, so each joint's (..., T) slice is contiguous in time.
    Computed in the factors' dtype (float32 for the dataset, which is stored as float32).
    """
    basis = joint_basis(timesteps).astype(factors.dtype, copy=False)
    return factors.reshape(*factors.shape[:-1], N_JOINTS, N_COEFFS) @ basis


def forward_kinematics(
    q1: Any, q2: Any, q3: Any, link_lengths: Sequence[float] = (0.5, 0.5)
) -> tuple[Any, Any, Any]:
    """End-effector position (x, y, z) of joint angles; any array shape, elementwise."""
    l1, l2 = link_lengths
    q23 = q2 + q3
    rho = l1 * np.cos(q2) + l2 * np.cos(q23)
    return rho * np.cos(q1), rho * np.sin(q1), l1 * np.sin(q2) + l2 * np.sin(q23)


def joint_positions(
    q1: Any, q2: Any, q3: Any, link_lengths: Sequence[float] = (0.5, 0.5)
) -> np.ndarray:
    """Base, elbow and end-effector positions of poses, shape (..., 3 points, 3 coords).

    For drawing the arm (figure 2, one pose; the animated traversal, a pose per time step): the
    elbow is the end of link 1.
    """
    elbow = np.stack(forward_kinematics(q1, q2, q3, (link_lengths[0], 0.0)), axis=-1)
    tip = np.stack(forward_kinematics(q1, q2, q3, link_lengths), axis=-1)
    return np.stack([np.zeros_like(tip), elbow, tip], axis=-2).astype(float)
