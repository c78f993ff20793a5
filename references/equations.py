"""The conservation laws of the cavity, one function each, written with FiPy terms.

All equations are dimensionless: length L (hot-to-cold wall distance),
velocity kappa0/L, time L^2/kappa0, temperature theta = (T - T0)/(T_h - T_c),
density rho/rho0, viscosity and conductivity mu/mu0, k/k0, pressure
rho0 kappa0^2/L^2.  In the Boussinesq mode rho = mu = k = 1.

The pseudo-time derivative is kept only to march to the steady state; the
steady equations are what the solution satisfies.  Each function returns a
FiPy equation whose matrix the SIMPLE loop (``references.solver``) sweeps.
"""
from __future__ import annotations

from fipy import (CentralDifferenceConvectionTerm, DiffusionTerm, ExponentialConvectionTerm,
                  HybridConvectionTerm, ImplicitSourceTerm, PowerLawConvectionTerm,
                  TransientTerm, UpwindConvectionTerm)

CONVECTION_SCHEMES = {
    "central": CentralDifferenceConvectionTerm,   # second order at every cell Peclet number
    "powerlaw": PowerLawConvectionTerm,           # central-like (2nd order) for |Pe| << 1, upwind for |Pe| > 10
    "exponential": ExponentialConvectionTerm,     # exact for 1-D steady convection-diffusion
    "hybrid": HybridConvectionTerm,               # central for |Pe| < 2, upwind beyond
    "upwind": UpwindConvectionTerm,               # first order
}


def momentum(u, rho, mass_flux, mass_divergence, viscosity, source, scheme="central"):
    r"""One Cartesian component u of the momentum balance.

    .. math::
        \rho\,\partial_t u + \nabla\cdot(\dot m\,u) - (\nabla\cdot\dot m)\,u
        = \nabla\cdot(\mathrm{Pr}\,\mu\,\nabla u) + S_u

    with the face mass flux :math:`\dot m = \rho_f \mathbf u_f` (Rhie--Chow
    face velocity), so the left side is :math:`\rho\,Du/Dt` (the continuity
    residual is subtracted).  :math:`S_u` holds the pressure gradient
    :math:`-\partial p/\partial x_i`, the buoyancy force and, for variable
    viscosity or a dilating flow, the remaining part of the viscous stress
    :math:`\nabla\cdot[\mu(\nabla\mathbf u^T - \tfrac23(\nabla\cdot\mathbf u)I)]`
    (Boussinesq: :math:`S = -\nabla p + \mathrm{Ra\,Pr}\,\theta\,\hat{\mathbf e}`,
    de Vahl Davis 1983; low Mach: :math:`S = -\nabla p + (\rho-\rho_r)\,
    \mathrm{Ra\,Pr}/(2\varepsilon)\,\hat{\mathbf g}`, Le Quéré et al. 2005).
    """
    convection = CONVECTION_SCHEMES[scheme]
    return (TransientTerm(coeff=rho, var=u) + convection(coeff=mass_flux, var=u)
            - ImplicitSourceTerm(coeff=mass_divergence, var=u)
            == DiffusionTerm(coeff=viscosity, var=u) + source)


def continuity_correction(p_corr, rho_d_face, mass_imbalance):
    r"""Mass conservation :math:`\nabla\cdot(\rho\mathbf u) = 0` as a SIMPLE pressure correction.

    With face velocities :math:`\mathbf u_f = \mathbf u^*_f - D_f\nabla p'_f`
    (:math:`D = V/a_P` of the momentum matrix), continuity becomes

    .. math:: \nabla\cdot(\rho_f D_f \nabla p') = \nabla\cdot(\rho_f \mathbf u^*_f)

    (Patankar 1980, ch. 6; Rhie & Chow 1983).  The steady form is used; the
    closed cavity's total mass is fixed instead through the thermodynamic
    pressure, see ``references.solver.thermodynamic_pressure``.
    """
    return DiffusionTerm(coeff=rho_d_face, var=p_corr) == mass_imbalance


def energy(theta, rho, mass_flux, mass_divergence, conductivity, source, scheme="central"):
    r"""Energy balance for the dimensionless temperature theta.

    .. math::
        \rho\,\partial_t\theta + \nabla\cdot(\dot m\,\theta) - (\nabla\cdot\dot m)\,\theta
        = \nabla\cdot(k\,\nabla\theta) + \frac{\gamma-1}{2\varepsilon\gamma}\frac{dp_{th}}{dt}

    which is :math:`\rho c_p DT/Dt = \nabla\cdot(k\nabla T) + dp_{th}/dt` made
    dimensionless with :math:`T = T_0(1 + 2\varepsilon\theta)` and
    :math:`p_{th}/(\rho_0 c_p T_0) = p^*_{th}(\gamma-1)/\gamma`.  ``source`` holds
    the last term (zero in the Boussinesq mode and at the steady state).
    """
    convection = CONVECTION_SCHEMES[scheme]
    return (TransientTerm(coeff=rho, var=theta) + convection(coeff=mass_flux, var=theta)
            - ImplicitSourceTerm(coeff=mass_divergence, var=theta)
            == DiffusionTerm(coeff=conductivity, var=theta) + source)
