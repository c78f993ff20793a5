"""Finite-volume reference solutions (FiPy) for the SPH verification harness.

The package solves the differentially heated square cavity in two modes,
Boussinesq and low-Mach (non-Boussinesq ideal gas), from the same scene files
as the SPH solver, and verifies itself against published benchmarks.

Modules, one job each:

* ``scene``       -- load a scene (through :mod:`sphv_common`) and read the keys this solver uses
* ``properties``  -- property laws mu(T), k(T): constant, Sutherland, CoolProp air
* ``grid``        -- the FiPy mesh and structured-grid operators (gradients, face averages)
* ``equations``   -- the conservation laws, one function each, written with FiPy terms
* ``solver``      -- the SIMPLE pseudo-time loop that drives the equations to steady state
* ``metrics``     -- Nusselt numbers, velocity extrema and centreline profiles
* ``linsolvers``  -- the FiPy linear-solver set-ups that may be chosen
* ``result``      -- assembling and writing ``result.json``
* ``cache``       -- provenance-keyed result cache
* ``published``   -- loader of the published benchmark tables
* ``bench_solvers`` -- timing of the linear-solver set-ups (``python -m references.bench_solvers``)
* ``cli``         -- ``sphv reference`` / ``python -m references``
"""
