"""Box-constrained QP backends for the differential IK step.

Every backend solves   min_x 0.5 x^T H x + f^T x   s.t.   lo <= x <= hi
for a small dense positive-definite H (7x7) and returns x, or None when the solver reports
anything but an optimal solution. The measurements behind the default are in
docs/control.md: DAQP called directly is the fastest and, being an active-set method,
puts active bounds exactly on the box (violations at rounding level).
"""
from __future__ import annotations

from typing import Protocol

import numpy as np


class BoxQPSolver(Protocol):
    name: str

    def solve(self, H: np.ndarray, f: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray | None:
        """The minimiser, or None when the problem was not solved to optimality."""
        ...


class DaqpSolver:
    """DAQP through its C extension: the box is passed as DAQP's simple bounds (no A rows)."""

    name = "daqp"

    def __init__(self) -> None:
        import daqp

        self._model = daqp.Model()  # one workspace, reused: no allocation per solve
        self._n = 0

    def solve(self, H: np.ndarray, f: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray | None:
        if f.size != self._n:
            self._n = f.size
            self._model.setup(H, f, np.zeros((0, f.size)), hi, lo)
        else:
            self._model.update(H=H, f=f, bupper=hi, blower=lo)
        x, _, exitflag, _ = self._model.solve()
        return x if exitflag in (1, 2) else None  # 1 optimal, 2 optimal with soft constraints


class OsqpSolver:
    """A persistent osqp.OSQP workspace: numeric update + warm start each call.

    Tolerances 1e-7 with polishing: OSQP's default 1e-3 exceeds a whole 1 ms joint step and
    broke velocity bounds in most steps (MEASURED.md).
    """

    name = "osqp"

    def __init__(self, eps: float = 1e-7) -> None:
        self._eps = eps
        self._qp = None
        self._triu: tuple[np.ndarray, np.ndarray] | None = None

    def _setup(self, H: np.ndarray, f: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> None:
        import osqp
        import scipy.sparse as sp

        n = f.size
        P = sp.csc_matrix(np.triu(np.ones((n, n))))  # dense upper-triangular pattern
        # Column-major order of the upper triangle = the order of P.data in CSC.
        self._triu = tuple(np.array(ix) for ix in zip(*[(r, c) for c in range(n) for r in range(c + 1)]))
        P.data[:] = H[self._triu]
        self._qp = osqp.OSQP()
        self._qp.setup(
            P, f, sp.identity(n, format="csc"), lo, hi,
            eps_abs=self._eps, eps_rel=self._eps, polishing=True, warm_starting=True, verbose=False,
        )

    def solve(self, H: np.ndarray, f: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray | None:
        if self._qp is None:
            self._setup(H, f, lo, hi)
        else:
            self._qp.update(Px=H[self._triu], q=f, l=lo, u=hi)
        res = self._qp.solve(raise_error=False)
        if res.info.status_val != 1:  # 1 = solved
            return None
        return np.asarray(res.x)


class QpsolversSolver:
    """Any backend through qpsolvers.solve_qp (a new problem each call: simplest, slowest)."""

    def __init__(self, backend: str = "daqp", **settings: float) -> None:
        import qpsolvers

        if backend not in qpsolvers.available_solvers:
            raise ValueError(f"qpsolvers has no solver {backend!r}; available: {qpsolvers.available_solvers}")
        self._solve_qp = qpsolvers.solve_qp
        self._backend = backend
        self._settings = settings
        self.name = f"qpsolvers+{backend}"

    def solve(self, H: np.ndarray, f: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray | None:
        return self._solve_qp(H, f, lb=lo, ub=hi, solver=self._backend, **self._settings)


def make_solver(name: str = "daqp") -> BoxQPSolver:
    """'daqp' (default), 'osqp' (persistent) or 'qpsolvers+<backend>'."""
    if name == "daqp":
        return DaqpSolver()
    if name == "osqp":
        return OsqpSolver()
    if name.startswith("qpsolvers+"):
        return QpsolversSolver(name.removeprefix("qpsolvers+"))
    raise ValueError(f"unknown QP solver {name!r}")
