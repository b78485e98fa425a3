"""(b) Second-order finite differences with SciPy's sparse shift-invert: N
intervals, unknowns y_1..y_N (y_0 = 0), the ghost values from y'(0) = 0 (y_-1 =
y_1) and the centred free-end conditions y''(1) = y'''(1) = 0, the pentadiagonal
L = -D^4 - sigma D^2 as a CSC matrix, and scipy.sparse.linalg.eigs(k=1) around
the guess 1 + 190i (the one follower's eigenvalue_near benches use). Timed: one
eigs call on the prebuilt matrix (ARPACK's shift-invert factorises A - shift I
with SuperLU inside it). Error: |eta - i omega0| / omega0 at sigma0."""

from common import emit, hopf_point  # first: it pins BLAS to one thread
import numpy as np  # noqa: E402
import scipy.sparse as sp  # noqa: E402
import scipy.sparse.linalg as sla  # noqa: E402

GUESS = 1.0 + 190.0j


def matrix(n, sigma):
    h = 1.0 / n
    d4 = np.array([1.0, -4.0, 6.0, -4.0, 1.0]) / h**4
    d2 = np.array([0.0, 1.0, -2.0, 1.0, 0.0]) / h**2
    stencil = -d4 - sigma * d2  # coefficients of y_{j-2} .. y_{j+2}
    rows, cols, vals = [], [], []

    def add(j, k, v):
        rows.append(j - 1)
        cols.append(k - 1)
        vals.append(v)

    for j in range(1, n + 1):
        for off, v in zip(range(-2, 3), stencil):
            k = j + off
            if k == 0:
                continue  # y_0 = 0
            if k == -1:
                add(j, 1, v)  # y_-1 = y_1 (y'(0) = 0)
            elif k == n + 1:  # y_{N+1} = 2 y_N - y_{N-1} (y''(1) = 0)
                add(j, n, 2 * v)
                add(j, n - 1, -v)
            elif k == n + 2:  # y_{N+2} = 4 y_N - 4 y_{N-1} + y_{N-2} (y'''(1) = 0)
                add(j, n, 4 * v)
                add(j, n - 1, -4 * v)
                add(j, n - 2, v)
            else:
                add(j, k, v)
    return sp.csc_matrix((vals, (rows, cols)), shape=(n, n), dtype=complex)


def main():
    sigma0, omega0 = hopf_point()
    for n in (1600, 6400):
        a = matrix(n, sigma0)

        def solve():
            return sla.eigs(a, k=1, sigma=GUESS, which="LM", return_eigenvectors=False)[0]

        error = float(abs(solve() - 1j * omega0) / omega0)
        emit(f"fd2_eigs_n{n}", solve, error, n=n)


if __name__ == "__main__":
    main()
