"""Type stubs of the extension module `follower.follower` (python/src/lib.rs).

Units: sigma is the dimensionless follower force (force L^2/B); eigenvalues eta
(time dependence y e^{eta t}), omega and eta are in units B/(zeta L^4); lambda omega0 is
the relaxation time in units of 1/omega0, De = lambda omega the Deborah number.
"""

from typing import Any, Literal, Optional, Sequence

import numpy as np
import numpy.typing as npt

__version__: str

MethodName = Literal["cheb", "fd2", "fd4", "shoot", "textbook"]
BaseName = Literal["clamped", "pinned"]
LoadName = Literal["tip", "distributed"]

class NotConverged(RuntimeError):
    """A computation that did not succeed (the CLI's exit 1); `result` holds what was
    computed all the same (a Spectrum whose tolerance was missed, a Critical with
    unpolished events), else None."""

    result: Optional[Any]

class Spectrum:
    """The leading eigenvalues at one sigma with an error estimate each."""

    sigma: float
    base: str
    load: str
    method: str
    n: Optional[int]
    eigenvalues: npt.NDArray[np.complex128]
    """Largest real part first; a complex pair upper (Im > 0) then lower."""
    errors: npt.NDArray[np.float64]
    """Absolute error estimate per eigenvalue, NaN where none can be had."""
    condition: npt.NDArray[np.float64]
    """Eigenvalue condition number in L2(0, 1), NaN where none."""
    resolved: npt.NDArray[np.bool_]
    error_method: str
    tolerance: Optional[float]
    tolerance_met: Optional[bool]
    resolution_choice: Literal["fixed", "automatic"]
    stopped: Optional[Literal["tolerance", "floor", "ladder"]]
    tried: list[int]
    """Resolutions the automatic choice tried, in order; `n` is the one that met the
    tolerance (or the best, where the estimates stopped falling)."""
    def to_json(self) -> str:
        """The result as `follower spectrum --json` prints it."""
    def to_dict(self) -> dict[str, Any]:
        """The parsed `to_json()`."""

class Critical:
    """The critical points of a sigma range."""

    base: str
    load: str
    method: str
    n: Optional[int]
    hopf: list[dict[str, Any]]
    """sigma, omega, deta_dsigma (complex a + b i), sigma_error, omega_error, deta_error,
    deta_source (how deta_dsigma was obtained)."""
    exceptional: list[dict[str, Any]]
    """sigma, eta, merge ("real_to_complex" | "complex_to_real"), sigma_error, eta_error."""
    real_crossings: list[dict[str, Any]]
    """sigma, deta_dsigma (float), sigma_error."""
    unpolished: list[dict[str, Any]]
    """kind, sigma_bracket, reason."""
    sigma_min: float
    sigma_max: float
    scan_step: float
    count: int
    """Eigenvalues followed at each grid point: at least 8, widened to every one with
    Re eta > 0 and the next three where the range needs more."""
    error_estimate: str
    resolution_choice: Optional[str]
    """Why n was chosen, where the default could not list the scan's eigenvalues."""
    def to_json(self) -> str:
        """The result as `follower critical --json` prints it."""
    def to_dict(self) -> dict[str, Any]:
        """The parsed `to_json()`."""

class Bifurcation:
    """The viscoelastic bifurcation curve sigma_c(lambda) for one beta."""

    beta: float
    base: str
    load: str
    branches: list[dict[str, npt.NDArray[np.float64]]]
    """Per branch: lam, lam_w0, sigma, sigma_over_sigma0, omega, omega_over_omega0, de."""
    peak: dict[str, float]
    folds: list[dict[str, float]]
    viscous: str
    tail: float
    def to_json(self) -> str:
        """The result as `follower bifurcation --json` prints it."""
    def to_dict(self) -> dict[str, Any]:
        """The parsed `to_json()`."""

class Check:
    """The paper's claims and the literature's, with their verdicts."""

    claims: list[dict[str, Any]]
    summary: dict[str, Any]
    literature: dict[str, Any]
    not_reproduced: list[str]
    def to_json(self) -> str:
        """The result as `follower check --json` prints it."""
    def to_dict(self) -> dict[str, Any]:
        """The parsed `to_json()`."""

def spectrum(
    sigma: float,
    method: MethodName = "cheb",
    n: Optional[int] = None,
    count: int = 6,
    base: BaseName = "clamped",
    load: LoadName = "tip",
    tol: Optional[float] = None,
    no_time_limit: bool = False,
) -> Spectrum:
    """The leading eigenvalues of L = -d^4/ds^4 - sigma d^2/ds^2 at sigma in [0, 10000];
    without n the method chooses its resolution. Raises ValueError on bad input,
    NotConverged when a solve does not converge or tol is not met."""

def critical(
    method: MethodName = "shoot",
    sigma_min: float = 0.0,
    sigma_max: float = 200.0,
    base: BaseName = "clamped",
    load: LoadName = "tip",
    n: Optional[int] = None,
    step: float = 1.0,
    no_time_limit: bool = False,
) -> Critical:
    """Hopf points, exceptional points and real crossings in [sigma_min, sigma_max],
    polished, with error estimates. Raises ValueError on bad input, NotConverged when
    an event could not be polished."""

def bifurcation(
    beta: float,
    lam_w0_max: float = 10.0,
    points: int = 200,
    base: BaseName = "clamped",
    load: LoadName = "tip",
) -> Bifurcation:
    """The viscoelastic bifurcation curve for a viscosity ratio beta in (0, 1), up to
    lambda omega0 = lam_w0_max, sampled at `points` values of De, with peak and folds."""

def check(only: Optional[Sequence[str]] = None) -> Check:
    """The paper's claims (or those in `only`) checked by every method; a claim not
    reproduced is a verdict in the result. Raises ValueError for an unknown id."""
