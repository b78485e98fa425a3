"""(a) The textbook Chebyshev collocation (Trefethen, Spectral Methods in MATLAB,
cheb.m): D on the N+1 Gauss-Lobatto points mapped to [0, 1], L = -D^4 - sigma D^2,
the four boundary rows (y(0) = y'(0) = 0 at s = 0, y''(1) = y'''(1) = 0 at s = 1)
replaced by the conditions and the four boundary unknowns eliminated, then all
eigenvalues of the (N-3)x(N-3) matrix with numpy.linalg.eigvals. Error: the
eigenvalue nearest i omega0 at sigma0, |eta - i omega0| / omega0."""

from common import emit, hopf_point  # first: it pins BLAS to one thread
import numpy as np  # noqa: E402


def cheb(n):
    """Trefethen's cheb.m: x_j = cos(pi j / n) (x_0 = 1) and the first-derivative matrix."""
    x = np.cos(np.pi * np.arange(n + 1) / n)
    c = np.hstack([2.0, np.ones(n - 1), 2.0]) * (-1.0) ** np.arange(n + 1)
    dx = x[:, None] - x[None, :]
    d = np.outer(c, 1.0 / c) / (dx + np.eye(n + 1))
    d -= np.diag(d.sum(axis=1))
    return x, d


def reduced_matrix(n, sigma):
    """The operator on the interior unknowns after eliminating the boundary ones."""
    _, d = cheb(n)
    d1 = 2.0 * d  # s = (1 + x) / 2, so d/ds = 2 d/dx; x_0 = 1 is s = 1, x_n = -1 is s = 0
    d2 = d1 @ d1
    d3 = d2 @ d1
    d4 = d2 @ d2
    op = -d4 - sigma * d2
    eye = np.eye(n + 1)
    bc = np.vstack([d2[0], d3[0], eye[n], d1[n]])  # y''(1), y'''(1), y(0), y'(0)
    b = np.array([0, 1, n - 1, n])
    i = np.arange(2, n - 1)
    # bc[:, b] y_b + bc[:, i] y_i = 0  =>  y_b = -bc[:, b]^-1 bc[:, i] y_i
    elim = -np.linalg.solve(bc[:, b], bc[:, i])
    return op[np.ix_(i, i)] + op[np.ix_(i, b)] @ elim


def main():
    sigma0, omega0 = hopf_point()
    target = 1j * omega0
    for n in (16, 20):
        a = reduced_matrix(n, sigma0)
        values = np.linalg.eigvals(a)
        error = float(np.min(np.abs(values - target)) / omega0)
        emit(f"collocation_eigvals_n{n}", lambda: np.linalg.eigvals(a), error, n=n)
        emit(f"collocation_build_eigvals_n{n}", lambda: np.linalg.eigvals(reduced_matrix(n, sigma0)), error, n=n)


if __name__ == "__main__":
    main()
