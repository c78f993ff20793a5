"""Kernel-gradient correction: SPH gradients exact for linear fields (numerics).

The SPH gradient grad f_a ~ sum_b V_b (f_b - f_a) grad_a W_ab reproduces a
linear field only where the first-moment matrix

    M_a = sum_b V_b (x_b - x_a) (x) grad_a W_ab = -sum_b V_b r_ab (x) r_ab (dW/dr)_ab / r_ab

is the identity: on an undisturbed lattice, not where the flow has strained
the particles into an anisotropic arrangement (the hyperbolic points of the
Taylor-Green vortex). The corrected gradient is M_a^{-1} times the sum
(Bonet & Lok 1999, Comput. Methods Appl. Mech. Eng. 180, 97, eq. 39;
Randles & Libersky 1996). M_a is symmetric; where it is near singular
(det M_a below ``MIN_DET``, a particle with too few or collinear neighbours)
the uncorrected sum is kept.
"""
from __future__ import annotations

from numba import njit

MIN_DET = 1e-3
"""Smallest det M_a (M = I on a full lattice) for which the correction is applied."""


@njit(inline="always", cache=True)
def moment_pair(vb, rx, ry, dwr):
    """Pair (a, b)'s contribution (xx, xy, yy) to M_a."""
    s = -vb * dwr
    return s * rx * rx, s * rx * ry, s * ry * ry


@njit(inline="always", cache=True)
def corrected(gx, gy, mxx, mxy, myy):
    """M^{-1} (gx, gy) for the symmetric M = [[mxx, mxy], [mxy, myy]] (unchanged if M is near singular)."""
    det = mxx * myy - mxy * mxy
    if det < MIN_DET:
        return gx, gy
    return (myy * gx - mxy * gy) / det, (mxx * gy - mxy * gx) / det


def gradient_weights(gx: str = "gsx", gy: str = "gsy") -> str:
    """Pair source of the weights V_b grad_a W_ab = V_b r_ab (dW/dr)/r, named ``gx``, ``gy``."""
    return f"{gx} = s_vol[b] * rx * dwr\n{gy} = s_vol[b] * ry * dwr\n"


def velocity_sums(acc, gx: str = "gsx", gy: str = "gsy", u: str = "u", v: str = "v") -> str:
    """Pair source of the uncorrected velocity-gradient sums S = sum_b V_b (u_b - u_a) (x) grad_a W_ab.

    ``acc`` names the accumulators (S_xx, S_xy, S_yx, S_yy), S_ij the sum for d_j u_i; ``gx``, ``gy``
    the weights of :func:`gradient_weights`; ``u``, ``v`` the neighbour's velocity fields (a wall's
    ghost velocity ``ud``, ``vd``). The corrected gradient is M_a^-1 applied to each row
    (:func:`corrected`); the continuity divergence, the compressible stress and the shift's
    velocity correction all gather S this way.
    """
    xx, xy, yx, yy = acc
    return (f"du = s_{u}[b] - d_u\ndv = s_{v}[b] - d_v\n"
            f"{xx} += du * {gx}\n{xy} += du * {gy}\n{yx} += dv * {gx}\n{yy} += dv * {gy}\n")


def moment_terms(stage):
    """The moment matrix M_a as a term of a pass (shared by the corrected pressure gradient and divergence)."""
    from .assembly import Term
    pair = "m0, m1, m2 = moment_pair(s_vol[b], rx, ry, dwr)\nmxx += m0\nmxy += m1\nmyy += m2\n"
    return [Term("moment matrix", stage, "M_a = -sum_b V_b r_ab (x) r_ab (dW/dr)/r",
                 acc={"mxx": "0.0", "mxy": "0.0", "myy": "0.0"}, pair={"fluid": pair, "walls": pair},
                 imports={"sph_core.gradient_correction": "moment_pair"})]
