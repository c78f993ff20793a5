"""The FiPy linear-solver set-ups the reference solver may use (SciPy back end).

``make(name, tolerance, iterations)`` returns a fresh FiPy solver.  Names:

* ``lu``        -- ``LinearLUSolver`` (SuperLU direct factorisation)
* ``gmres``     -- ``LinearGMRESSolver`` with an ILU preconditioner
* ``bicgstab``  -- ``LinearBicgstabSolver`` with an ILU preconditioner
* ``pcg``       -- ``LinearPCGSolver`` (symmetric systems only: the pressure correction)
* ``cgs``       -- ``LinearCGSSolver`` with an ILU preconditioner
* ``gmres-jacobi``, ``bicgstab-jacobi`` -- the same Krylov solvers with a Jacobi preconditioner

Which set-up is fastest for this problem is measured by
``python -m references.bench_solvers`` and recorded in the report;
the default chosen in ``references.scene`` follows that measurement.
"""
from __future__ import annotations

import fipy
from fipy.solvers.scipy import (LinearBicgstabSolver, LinearCGSSolver, LinearGMRESSolver,
                                LinearLUSolver, LinearPCGSolver)
from fipy.solvers.scipy.preconditioners import ILUPreconditioner, JacobiPreconditioner

NAMES = ("lu", "gmres", "bicgstab", "pcg", "cgs", "gmres-jacobi", "bicgstab-jacobi")


def make(name: str, tolerance: float = 1e-8, iterations: int = 500):
    """A FiPy solver object for ``name`` (see module docstring).

    The tolerance is relative to the residual of the initial guess
    (``criterion="initial"``): inside SIMPLE every solve starts from the last
    iterate, and FiPy's default criterion (relative to the right-hand side)
    would let a solve return the unchanged guess once the outer residual is
    small, which stalls the outer iteration (measured: residuals froze at
    1e-5 of |b|).
    """
    if name == "lu":
        return LinearLUSolver(tolerance=1e-14, criterion="initial", iterations=2)
    if name == "gmres-jacobi":
        return LinearGMRESSolver(tolerance=tolerance, criterion="initial", iterations=iterations, precon=JacobiPreconditioner())
    if name == "bicgstab-jacobi":
        return LinearBicgstabSolver(tolerance=tolerance, criterion="initial", iterations=iterations, precon=JacobiPreconditioner())
    if name == "gmres":
        return LinearGMRESSolver(tolerance=tolerance, criterion="initial", iterations=iterations, precon=ILUPreconditioner())
    if name == "bicgstab":
        return LinearBicgstabSolver(tolerance=tolerance, criterion="initial", iterations=iterations, precon=ILUPreconditioner())
    if name == "cgs":
        return LinearCGSSolver(tolerance=tolerance, criterion="initial", iterations=iterations, precon=ILUPreconditioner())
    if name == "pcg":
        return LinearPCGSolver(tolerance=tolerance, criterion="initial", iterations=iterations, precon=JacobiPreconditioner())
    raise ValueError(f"unknown linear solver {name!r}; accepted: {', '.join(NAMES)}")


def versions() -> dict:
    """Versions of FiPy and of its linear-solver back end."""
    import scipy

    return {"fipy": fipy.__version__, "solver_suite": fipy.solvers.solver_suite if hasattr(fipy.solvers, "solver_suite") else "scipy",
            "scipy": scipy.__version__}
