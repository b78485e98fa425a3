"""follower: the numerics of an elastic filament under a follower force.

The spectrum of L = -d^4/ds^4 - sigma d^2/ds^2 with y(0) = y'(0) = y''(1) = y'''(1) = 0
(Hopf point sigma0 ~ 37.7, omega0 ~ 191), computed by the Rust crate `follower`:
each function returns what the CLI's `--json` gives for the same inputs.

- spectrum(sigma, ...): leading eigenvalues (NumPy complex128) with error estimates;
- critical(...): Hopf points, exceptional points and real crossings in a sigma range;
- bifurcation(beta, ...): the viscoelastic bifurcation curve (NumPy arrays per branch);
- check(...): the paper's claims and their verdicts.

Bad input raises ValueError; a computation that did not succeed raises NotConverged.
"""

from .follower import (
    Bifurcation,
    Check,
    Critical,
    NotConverged,
    Spectrum,
    __version__,
    bifurcation,
    check,
    critical,
    spectrum,
)

__all__ = [
    "Bifurcation",
    "Check",
    "Critical",
    "NotConverged",
    "Spectrum",
    "__version__",
    "bifurcation",
    "check",
    "critical",
    "spectrum",
]
