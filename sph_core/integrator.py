"""Time integration: kick-drift-kick (velocity Verlet) with one force evaluation per step.

    v^{n+1/2} = v^n + dt/2 a^n,          T^{n+1/2} = T^n + dt/2 (dT/dt)^n,
    x^{n+1}   = x^n + dt v^{n+1/2},
    evaluate a^{n+1}, (dT/dt)^{n+1} at x^{n+1}, v^{n+1/2}, T^{n+1/2},
    v^{n+1}   = v^{n+1/2} + dt/2 a^{n+1}, T^{n+1} = T^{n+1/2} + dt/2 (dT/dt)^{n+1}.

Second order and symplectic for position-dependent forces (Verlet 1967;
Monaghan 2005, sec. 9). Continuity density, when used, is advanced with the
positions, not with the velocities:

    rho^{n+1} = rho^n + dt (drho/dt)(x^{n+1}, v^{n+1/2}),

before the pressure of the force evaluation is formed. Velocity and density
then alternate as in a staggered leapfrog of the acoustic system, which is
stable for c0 k dt < 2; kicking rho with the velocities (both from one
evaluation) amplifies acoustic modes (the Taylor-Green vortex at Re 100 grew
unbounded by t = 1).
Particle shifting (:mod:`.shifting`), when the scene asks for it, follows the
step, with the gradients of its force evaluation.
"""
from __future__ import annotations


def _kick(sim, half):
    f = sim.fluid
    if f.u is not None:
        f.u += half * f.ax
        f.v += half * f.ay
    if f.T is not None:
        f.T += half * f.dT


def kick_drift_kick(sim, dt: float) -> None:
    """Advance ``sim`` by one step dt."""
    half = 0.5 * dt
    _kick(sim, half)
    f = sim.fluid
    if f.u is not None:
        f.x += dt * f.u
        f.y += dt * f.v
        sim.wrap_periodic()
    sim.evaluate(dt)
    _kick(sim, half)
    sim.shift(dt)
    sim.t += dt
    sim.step_count += 1
