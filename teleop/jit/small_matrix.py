"""Small dense matrix products and SPD inverses as compiled loops.

For the (at most 6 x 7) blocks of the decomposition, loops compiled by numba beat both numpy
(call overhead) and BLAS (setup overhead); they also need no SciPy, which numba's own
``np.dot`` would. Names follow BLAS: ``tn`` is A^T B, ``nt`` is A B^T.
"""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit


@njit
def matmul(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """A B."""
    n, k = A.shape
    p = B.shape[1]
    out = np.zeros((n, p))
    for i in range(n):
        for r in range(k):
            a = A[i, r]
            for j in range(p):
                out[i, j] += a * B[r, j]
    return out


@njit
def matmul_tn(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """A^T B."""
    k, n = A.shape
    p = B.shape[1]
    out = np.zeros((n, p))
    for r in range(k):
        for i in range(n):
            a = A[r, i]
            for j in range(p):
                out[i, j] += a * B[r, j]
    return out


@njit
def matmul_nt(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """A B^T."""
    n, k = A.shape
    p = B.shape[0]
    out = np.zeros((n, p))
    for i in range(n):
        for j in range(p):
            s = 0.0
            for r in range(k):
                s += A[i, r] * B[j, r]
            out[i, j] = s
    return out


@njit
def matvec(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """A x."""
    n, k = A.shape
    out = np.zeros(n)
    for i in range(n):
        s = 0.0
        for r in range(k):
            s += A[i, r] * x[r]
        out[i] = s
    return out


@njit
def matvec_t(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """A^T x."""
    k, n = A.shape
    out = np.zeros(n)
    for r in range(k):
        a = x[r]
        for i in range(n):
            out[i] += A[r, i] * a
    return out


@njit
def dot(a: np.ndarray, b: np.ndarray) -> float:
    """a^T b."""
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i] * b[i]
    return s


@njit
def quadratic_form(A: np.ndarray, x: np.ndarray) -> float:
    """x^T A x."""
    n = x.shape[0]
    s = 0.0
    for i in range(n):
        for j in range(n):
            s += x[i] * A[i, j] * x[j]
    return s


@njit
def symmetrize(A: np.ndarray) -> np.ndarray:
    """(A + A^T) / 2."""
    n = A.shape[0]
    out = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            out[i, j] = 0.5 * (A[i, j] + A[j, i])
    return out


@njit
def cholesky(A: np.ndarray) -> np.ndarray:
    """Lower factor L of A = L L^T; NaN-filled when A is not positive definite."""
    n = A.shape[0]
    L = np.zeros((n, n))
    for j in range(n):
        d = A[j, j]
        for r in range(j):
            d -= L[j, r] * L[j, r]
        if not d > 0.0:
            L[:, :] = np.nan
            return L
        L[j, j] = np.sqrt(d)
        for i in range(j + 1, n):
            s = A[i, j]
            for r in range(j):
                s -= L[i, r] * L[j, r]
            L[i, j] = s / L[j, j]
    return L


@njit
def spd_determinant(A: np.ndarray) -> float:
    """det(A) for a symmetric A: prod(diag L)^2, or 0 when A is not positive definite."""
    L = cholesky(A)
    det = 1.0
    for i in range(A.shape[0]):
        if not L[i, i] > 0.0:
            return 0.0
        det *= L[i, i] * L[i, i]
    return det


@njit
def spd_inverse(A: np.ndarray) -> np.ndarray:
    """A^-1 for a symmetric positive definite A, by Cholesky (exactly symmetric result).

    NaN when A is not positive definite (a singular Jacobian without damping): the caller's
    non-finite checks then say so.
    """
    n = A.shape[0]
    L = cholesky(A)
    Linv = np.zeros((n, n))  # L^-1, lower triangular, by forward substitution
    for j in range(n):
        Linv[j, j] = 1.0 / L[j, j]
        for i in range(j + 1, n):
            s = 0.0
            for r in range(j, i):
                s -= L[i, r] * Linv[r, j]
            Linv[i, j] = s / L[i, i]
    out = np.empty((n, n))
    for i in range(n):
        for j in range(i + 1):
            s = 0.0
            for r in range(i, n):
                s += Linv[r, i] * Linv[r, j]
            out[i, j] = s
            out[j, i] = s
    return out


@njit
def spd_solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """X with A x = b for a symmetric positive definite A (Cholesky)."""
    n = A.shape[0]
    L = cholesky(A)
    y = np.empty(n)
    for i in range(n):
        s = b[i]
        for r in range(i):
            s -= L[i, r] * y[r]
        y[i] = s / L[i, i]
    x = np.empty(n)
    for i in range(n - 1, -1, -1):
        s = y[i]
        for r in range(i + 1, n):
            s -= L[r, i] * x[r]
        x[i] = s / L[i, i]
    return x


@njit
def symmetric_eigenvalues(A: np.ndarray) -> np.ndarray:
    """Eigenvalues of a symmetric A in ascending order, by cyclic Jacobi rotations.

    Each rotation in the (p, q) plane zeroes a_pq (t = tan of the angle, the smaller root of
    t^2 + 2 t theta - 1 = 0, theta = (a_qq - a_pp) / (2 a_pq)); sweeps repeat until the
    off-diagonal part is below round-off of the diagonal. For the Gram matrices of a task
    Jacobian (at most 6 x 6) a handful of sweeps suffice, and small eigenvalues keep their
    relative accuracy.
    """
    n = A.shape[0]
    a = symmetrize(A)
    for _ in range(64):
        off = diag = 0.0
        for p in range(n):
            diag += a[p, p] * a[p, p]
            for q in range(p + 1, n):
                off += a[p, q] * a[p, q]
        if off <= 1e-36 * diag:
            break
        for p in range(n - 1):
            for q in range(p + 1, n):
                if a[p, q] != 0.0:
                    _jacobi_rotate(a, p, q)
    out = np.empty(n)
    for i in range(n):
        out[i] = a[i, i]
    return np.sort(out)


@njit
def _jacobi_rotate(a: np.ndarray, p: int, q: int) -> None:
    """Rotate in place, a <- R^T a R, by the plane rotation R in (p, q) that zeroes a[p, q]."""
    theta = (a[q, q] - a[p, p]) / (2.0 * a[p, q])
    t = 1.0 / (abs(theta) + np.sqrt(theta * theta + 1.0))
    t = -t if theta < 0.0 else t
    c = 1.0 / np.sqrt(t * t + 1.0)
    s = t * c
    for k in range(a.shape[0]):
        akp, akq = a[k, p], a[k, q]
        a[k, p], a[k, q] = c * akp - s * akq, s * akp + c * akq
    for k in range(a.shape[0]):
        apk, aqk = a[p, k], a[q, k]
        a[p, k], a[q, k] = c * apk - s * aqk, s * apk + c * aqk
