"""(c) The characteristic determinant in float64 with SciPy: Phi = expm(A) for the
first-order system y' = A y, A = [[0,1,0,0],[0,0,1,0],[0,0,0,1],[-eta,0,-sigma,0]],
from y(0) = y'(0) = 0, D(eta, sigma) = det [[Phi22, Phi23], [Phi32, Phi33]]
(0-based: y'' and y''' at s = 1 from the free initial columns). The Hopf point
solves Re D = Im D = 0 at eta = i omega in (sigma, omega) by Newton, the Jacobian
from scipy.linalg.expm_frechet (D_sigma and i D_eta, exact to rounding), from the
seed (37.7, 191) until the relative step is below 1e-12 (Newton converges
quadratically, so the error after that step is at the rounding floor, ~1e-14). Error: the relative
errors in sigma0 and omega0."""

from common import emit, hopf_point  # first: it pins BLAS to one thread
import numpy as np  # noqa: E402
from scipy.linalg import expm_frechet  # noqa: E402

SEED = (37.7, 191.0)


def minor(p):
    return p[2, 2] * p[3, 3] - p[2, 3] * p[3, 2]


def minor_derivative(p, dp):
    return dp[2, 2] * p[3, 3] + p[2, 2] * dp[3, 3] - dp[2, 3] * p[3, 2] - p[2, 3] * dp[3, 2]


def d_and_gradient(sigma, omega):
    """D(i omega, sigma), D_sigma and D_omega = i D_eta."""
    a = np.zeros((4, 4), dtype=complex)
    a[0, 1] = a[1, 2] = a[2, 3] = 1.0
    a[3, 0] = -1j * omega
    a[3, 2] = -sigma
    e_sigma = np.zeros((4, 4), dtype=complex)
    e_sigma[3, 2] = -1.0
    e_omega = np.zeros((4, 4), dtype=complex)
    e_omega[3, 0] = -1j
    p, dp_sigma = expm_frechet(a, e_sigma)
    dp_omega = expm_frechet(a, e_omega, compute_expm=False)
    return minor(p), minor_derivative(p, dp_sigma), minor_derivative(p, dp_omega)


def hopf_newton(sigma, omega, max_steps=12):
    for steps in range(1, max_steps + 1):
        d, ds, dw = d_and_gradient(sigma, omega)
        jac = np.array([[ds.real, dw.real], [ds.imag, dw.imag]])
        step = np.linalg.solve(jac, -np.array([d.real, d.imag]))
        sigma, omega = sigma + step[0], omega + step[1]
        if abs(step[0]) <= 1e-12 * abs(sigma) and abs(step[1]) <= 1e-12 * abs(omega):
            break
    return sigma, omega, steps


def main():
    sigma0, omega0 = hopf_point()
    sigma, omega, steps = hopf_newton(*SEED)
    error = {"sigma": abs(sigma - sigma0) / sigma0, "omega": abs(omega - omega0) / omega0}
    emit("determinant_newton_hopf", lambda: hopf_newton(*SEED), error, newton_steps=steps)


if __name__ == "__main__":
    main()
