"""Exact solutions of the analytic verification cases.

* Conduction in a rectangle with all walls at T_w, uniform initial T_i
  (Carslaw & Jaeger 1959, sec. 5.4; double Fourier sine series):
      T = T_w + (T_i - T_w) sum_{m,n odd} 16/(pi^2 m n) sin(m pi x/Lx) sin(n pi y/Ly)
                 exp(-kappa pi^2 (m^2/Lx^2 + n^2/Ly^2) t).
* Taylor-Green vortex (Taylor & Green 1937), periodic square of side L:
      |u|max(t) = U exp(-8 pi^2 nu t / L^2).
* Body-force-driven plane Poiseuille flow from rest between walls at y = 0, L
  (Morris et al. 1997, eq. 21):
      u = F/(2 nu) y (L - y) - sum_n 4 F L^2/(nu pi^3 (2n+1)^3) sin((2n+1) pi y/L) exp(-(2n+1)^2 pi^2 nu t/L^2).
"""
from __future__ import annotations

import math

import numpy as np


def conduction_square(x, y, t, kappa, size, t_wall, t_init, modes=199):
    """Temperature of the walled rectangle at time t (series to mode ``modes``)."""
    lx, ly = size
    total = np.zeros_like(np.asarray(x, dtype=float))
    odd = np.arange(1, modes + 1, 2)
    sx = [np.sin(m * math.pi * x / lx) for m in odd]
    sy = [np.sin(n * math.pi * y / ly) for n in odd]
    for i, m in enumerate(odd):
        for j, n in enumerate(odd):
            decay = math.exp(-kappa * math.pi ** 2 * (m * m / lx ** 2 + n * n / ly ** 2) * t)
            if decay < 1e-16:
                continue
            total += 16.0 / (math.pi ** 2 * m * n) * decay * sx[i] * sy[j]
    return t_wall + (t_init - t_wall) * total


def taylor_green_speed_max(t, nu, amplitude=1.0, length=1.0):
    """Exact max |u| of the decaying Taylor-Green vortex."""
    return amplitude * math.exp(-8.0 * math.pi ** 2 * nu * t / length ** 2)


def taylor_green_velocity(x, y, t, nu, amplitude=1.0, length=1.0):
    """Exact (u, v) of the Taylor-Green vortex."""
    k = 2.0 * math.pi / length
    f = amplitude * math.exp(-2.0 * k * k * nu * t)
    return -f * np.cos(k * x) * np.sin(k * y), f * np.sin(k * x) * np.cos(k * y)


def poiseuille_velocity(y, t, force, nu, width, terms=200):
    """Start-up plane Poiseuille velocity u(y, t) between walls at y = 0 and y = width."""
    y = np.asarray(y, dtype=float)
    u = force / (2.0 * nu) * y * (width - y)
    if math.isinf(t):
        return u
    for n in range(terms):
        k = 2 * n + 1
        u = u - 4.0 * force * width ** 2 / (nu * math.pi ** 3 * k ** 3) * np.sin(k * math.pi * y / width) \
            * math.exp(-k * k * math.pi ** 2 * nu * t / width ** 2)
    return u
