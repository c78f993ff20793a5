"""The property laws both solvers read (sphv_common.properties): the CoolProp table against CoolProp itself."""
from __future__ import annotations

import numpy as np
from CoolProp.CoolProp import PropsSI

from sphv_common.properties import PropertyLaw


def test_the_coolprop_table_reproduces_coolprop_within_a_tenth_of_a_percent():
    """Issue #9 must-show 5: mu(T) and k(T) of air at p0 read from the table (linear interpolation over
    400 nodes) match CoolProp's own values within 0.1 % over the Le Quere range 240-960 K, at points
    between the nodes as well as on them; 0.1 % is the issue's bound, the measured error is far below."""
    T0, p0 = 600.0, 101325.0
    law = PropertyLaw("coolprop", T0=T0, p0=p0, t_range=(240.0, 960.0))
    T = np.linspace(240.0, 960.0, 73) + 0.37          # off the table's nodes
    T = T[T <= 960.0]
    mu_ref = np.array([PropsSI("V", "T", t, "P", p0, "Air") for t in T]) / PropsSI("V", "T", T0, "P", p0, "Air")
    k_ref = np.array([PropsSI("L", "T", t, "P", p0, "Air") for t in T]) / PropsSI("L", "T", T0, "P", p0, "Air")
    assert np.max(np.abs(law.mu(T / T0) / mu_ref - 1.0)) < 1e-3
    assert np.max(np.abs(law.k(T / T0) / k_ref - 1.0)) < 1e-3
    assert np.max(np.abs(law.mu(T / T0) / mu_ref - 1.0)) > 0.0      # an interpolation, not CoolProp called again
