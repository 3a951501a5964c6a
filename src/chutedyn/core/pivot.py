"""The pivot point Q (paper Sec. III.G, Eqs. 37-46).

Q lies on the line P_L P_C at the distance L_L from the capsule, chosen so that
``a^Q . b3 = 0`` for undamped small oscillations (Eqs. 38-41).
"""

from __future__ import annotations


def pivot_distance(m_C, g, W_C, W_tot, C_A, C_N_alpha, L):
    """Distance from P_L to the pivot point Q (Eq. 41) [m].

    ``L_L = m_C g C_A L / [(m_C g - W_C) C_A + W_tot C_N_alpha]``.

    The denominator is ``m_C L C_A omega_n^2`` (Eq. 32); where it is not positive the
    system is statically divergent and Eq. 41 has no physical meaning (the value is
    returned as computed, negative or infinite, and flagged by the regime).
    """
    return m_C * g * C_A * L / ((m_C * g - W_C) * C_A + W_tot * C_N_alpha)


def pivot_offset(R_L, L_L):
    """Signed offset ``R_L - L_L`` of Q from B* along b1 [m] (Eq. 37: r^{B*Q} = (R_L - L_L) b1)."""
    return R_L - L_L
