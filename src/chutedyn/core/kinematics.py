"""Kinematics of points fixed on the dumbbell line (paper Table 1, Eqs. 1-8).

Conventions (paper Sec. III.A): n1 horizontal, n3 down, n2 = n3 x n1 into the page;
b1 from P_C towards P_L; theta is the swing angle with ``n1 . b1 = sin(theta)`` and
``n3 . b1 = cos(theta)`` (Table 1). Planar vectors are pairs of components,
``(x1, x3)`` in the n basis or ``(b1, b3)`` in the b basis.

A point fixed on the line is located by its signed offset ``d`` from B* along b1
(``r^{B*P} = d b1``): ``d = R_L`` for P_L, ``d = -R_C`` for P_C, ``d = R_L - L_L``
for the pivot point Q.
"""

from __future__ import annotations

import numpy as np


def b1_in_n(theta):
    """Components ``(n1, n3)`` of unit vector b1 (Table 1, first column)."""
    return np.sin(theta), np.cos(theta)


def b3_in_n(theta):
    """Components ``(n1, n3)`` of unit vector b3 (Table 1, third column)."""
    return -np.cos(theta), np.sin(theta)


def b_to_n(theta, v_b1, v_b3):
    """Express a planar vector given in the b basis in the n basis (Table 1).

    Returns
    -------
    tuple of array
        ``(v . n1, v . n3)``.
    """
    s, c = np.sin(theta), np.cos(theta)
    return v_b1 * s - v_b3 * c, v_b1 * c + v_b3 * s


def n_to_b(theta, v_n1, v_n3):
    """Express a planar vector given in the n basis in the b basis (Table 1).

    Returns
    -------
    tuple of array
        ``(v . b1, v . b3)``.
    """
    s, c = np.sin(theta), np.cos(theta)
    return v_n1 * s + v_n3 * c, -v_n1 * c + v_n3 * s


def point_velocity_b(vB_b1, vB_b3, d, theta_dot):
    """Velocity in N of the point ``d b1`` from B*, in the b basis (Eqs. 5-6).

    ``v = v^{B*} + omega x (d b1) = v^{B*} - d theta_dot b3`` with ``omega = theta_dot b2``
    (Eq. 1).
    """
    return np.broadcast_to(vB_b1, np.broadcast(vB_b1, d).shape), vB_b3 - d * theta_dot


def point_acceleration_b(aB_b1, aB_b3, d, theta_dot, theta_ddot):
    """Acceleration in N of the point ``d b1`` from B*, in the b basis (Eqs. 7-8, 37).

    ``a = a^{B*} + alpha x (d b1) + omega x (omega x d b1)
    = a^{B*} - d (theta_ddot b3 + theta_dot^2 b1)`` (Eqs. 1-2).
    """
    return aB_b1 - d * theta_dot**2, aB_b3 - d * theta_ddot
