//! Chebyshev collocation at Chebyshev–Lobatto points, in the *integrated*
//! (fourth-derivative) formulation, whose boundary conditions are built into the
//! basis.
//!
//! # Construction
//!
//! Nodes `x_j = cos(pi j / N)`, `j = 0..N`, mapped to `s_j = (1 + x_j)/2`. The
//! unknowns are the nodal values `u_j = y''''(s_j)`; `u` is the degree-`N`
//! interpolant `u(s) = sum_k a_k T_k(2s - 1)`, and `y` is *defined* from it by four
//! exact integrations whose four constants are the four boundary conditions:
//!
//! ```text
//! y'''(s) = -int_s^1 u,      y''(s) = -int_s^1 y''',      (y''(1) = y'''(1) = 0)
//! y'(s)   =  int_0^s y'',    y(s)   =  int_0^s y',        (y(0) = y'(0) = 0)
//! ```
//!
//! so `y` is a polynomial of degree `N + 4` that satisfies all four conditions
//! exactly for every `u`. With the (N+1)x(N+1) matrices `J0: u -> y(s_j)` and
//! `J2: u -> y''(s_j)`, collocating `-y'''' - sigma y'' = eta y` at all `N + 1`
//! Lobatto points gives the pencil
//!
//! ```text
//! A(sigma) u = eta B u,   A(sigma) = A0 + sigma A1,   A0 = -I,   A1 = -J2,   B = J0,
//! ```
//!
//! linear in `sigma` exactly (the boundary elimination does not involve `sigma`).
//! `J0`, `J2` are assembled as products of well-conditioned maps: values ->
//! Chebyshev coefficients (the DCT-I, norm O(1)), the coefficient recurrence
//! `int T_k = T_{k+1}/(2(k+1)) - T_{k-1}/(2(k-1))` (norm <= 1), the endpoint
//! constants (`T_k(+-1) = (+-1)^k`), and evaluation `T_k(x_j) = cos(pi jk/N)` with
//! `jk` reduced mod `2N`. No differentiation matrix appears anywhere.
//!
//! # The four problems (issue 12)
//!
//! **Distributed load.** A uniform tangential follower density `q` (`sigma = q L^3/B`)
//! pushing toward the base: the tangential balance `T' = q` with `T(1) = 0` gives the
//! tension `T = -sigma (1 - s)`; the normal balance has the tension term
//! `(T y')' = sigma y' - sigma (1 - s) y''` and the density's normal component
//! `-sigma y'`, whose `y'` parts cancel: `eta y = -y'''' - sigma (1 - s) y''`. The
//! basis is unchanged; only `A1 = -diag(a(s_j)) J2` with `a = Problem::tension`, so
//! `A(sigma)` stays linear in `sigma` and `eta' = w^H A1 v / w^H B v` as before.
//!
//! **Pinned base**, `y(0) = y''(0) = 0`. `y'''` and `y''` are fixed by the free end as
//! before; `y' = c + int_0^s y''` and `y = c s + int_0^s y'` with one free slope
//! `c = y'(0)`, and `y''(0) = -int_0^1 y''' = int_0^1 t u(t) dt = r^T u = 0` is one
//! linear constraint (`r` = the row of `J2` at `s = 0`). Rather than border the pencil
//! with an extra row (two zero rows of `B`, one of them an `eta = infinity` that
//! rounding leaves among the true `mu ~ 1e-16` at N >= 150, measured), `u = Q z` with
//! `Q` the `N` columns `!= p` of the Householder reflector `H` that maps `r` to a
//! multiple of `e_p` (an orthonormal basis of `r^T u = 0`, so nothing is amplified),
//! and column `p` carries `c`:
//!
//! ```text
//! A(sigma) = -[Q + sigma diag(a) J2 Q, 0],   B = [J0 Q, s],     unknowns (z, c)
//! ```
//!
//! Same order `N + 1` as the clamped pencil, one zero row of `B` (`s = 0`) as before.
//! `A`'s column `c` is zero (`L s = 0`): the rigid rotation `y = s`, `eta = 0`, is an
//! exact eigenpair for every sigma, and `A` is singular. A pinned filament also has
//! real eigenvalues crossing 0 (divergence; e.g. pinned/tip `eta = -2.31` at
//! `sigma = 20`, `+221.6` at 37.7). So the inverted problem is shifted,
//! `M = (A - tau B)^{-1} B`, `eta = tau + 1/mu`, with `tau = 2 b + 100`,
//! `b = problem::max_real_part(sigma) = sigma^2/4` (the rigid mode is then *computed*,
//! to `~ eps tau`, and listed; `Spectrum::rigid_mode` finds it). Why that `tau`: the
//! absolute error of `eta_j` is `~ eps |eta_j - tau|^2 / d`, `d` the distance from
//! `tau` to the spectrum (`||M|| ~ 1/d`); every eigenvalue has `Re eta <= b`, so
//! `d >= tau - b`, and the worst case `(b + x)^2 / x` over `x = tau - b` is least at
//! `x = b`. The constant 100 is of the order of the pinned-free beam's first
//! `|eta| = 237.7` at sigma = 0 and balances the rigid mode's `eps tau` against the
//! first mode's `eps (237.7 + tau)^2 / tau` (100 vs 10 and 1000 measured: rigid mode
//! 6e-14 / 5e-15 / 1e-12 at sigma = 0, first mode 1e-16 .. 4e-15 relative).
//! The slope column's scale (`s`, or 0.1 s, or 10 s) changed no error by more than
//! rounding noise. A clamped base keeps `tau = 0`: no clamped eigenvalue is 0 (Beck's
//! and Leipholz's columns have no divergence), and the paper's path is bit for bit
//! the one before issue 12.
//!
//! Measured (`chebyshev::tests::measure_problems`, release build): worst difference
//! of the six leading eigenvalues from N = 300, relative to `max(|eta|, 1)` (so the
//! rigid mode and values near 0 count absolutely):
//!
//! | problem, sigma | N = 12 | 16 | 20 | 24 | 32 | 50 | 100 | 200 |
//! |---|---|---|---|---|---|---|---|---|
//! | clamped/tip, 0 / 20 / 37.7 / 100 | 2e-3 .. 3e-3 | 4e-7 .. 7e-7 | 1e-10 .. 2e-10 | 1e-13 .. 4e-13 | 1e-13 .. 3e-13 | 2e-13 .. 4e-13 | 2e-14 .. 3e-13 | 1e-13 .. 4e-13 |
//! | pinned/tip, 0 / 20 / 37.7 | 5e-4 .. 6e-4 | 2e-8 | 8e-11 .. 9e-11 | 2e-14 .. 1e-12 | 1e-13 .. 3e-12 | 4e-14 .. 3e-12 | 2e-14 .. 2e-12 | 9e-14 .. 2e-12 |
//! | pinned/tip, 100 | 7e-4 | 2e-8 | 1e-10 | 1e-11 | 9e-12 | 2e-11 | 6e-12 | 8e-12 |
//! | clamped/distributed, 0 / 20 / 37.7 / 100 | 2e-3 | 2e-7 .. 4e-7 | 1e-10 .. 4e-10 | 2e-13 .. 1e-12 | 7e-14 .. 7e-13 | 7e-14 .. 9e-13 | 6e-14 .. 5e-13 | 8e-14 .. 4e-13 |
//! | pinned/distributed, 0 / 20 / 37.7 | 2e-4 .. 5e-4 | 2e-8 .. 9e-8 | 8e-11 .. 1e-10 | 2e-14 .. 6e-13 | 1e-13 .. 7e-13 | 4e-14 .. 6e-13 | 3e-14 .. 2e-13 | 6e-14 .. 8e-13 |
//! | pinned/distributed, 100 | 6e-4 | 3e-7 | 1e-10 | 1e-11 | 5e-12 | 6e-12 | 1e-11 | 1e-11 |
//!
//! Near a real crossing of a pinned base (pinned/tip: between sigma = 20.19 and
//! 20.20) the crossing eigenvalue and the rigid one meet at 0 in a Jordan block of `L`
//! (0 has geometric multiplicity 1: `y = s` is the only static solution), so each is
//! conditioned like `1/|eta|`: measured ~5e-10 absolute at `eta = -2.8e-3`
//! (sigma = 20.1905, N = 24 and 40), against 1e-12 at `eta = -0.13` (sigma = 20.18).
//! Their sum is well conditioned (what `critical` tracks there).
//!
//! Geometric convergence to N ~ 24 on every problem, then a flat floor. The pinned
//! floor at sigma = 100 (~1e-11) is the rigid mode's absolute `eps tau`,
//! `tau = 5100`: relative to the leading `|eta| ~ 2087` it is 5e-15, and the
//! non-rigid values sit at the clamped floor. At [`DEFAULT_N`] every problem trusts
//! at least 8 eigenvalues at every sigma in `[0, 200]` (step 0.5; fewest at
//! sigma = 0); the cost per call is in `# Cost` below.
//!
//! # Why this and not row replacement or elimination with `D^4`
//!
//! Both textbook variants carry `D^4` (entries ~ `N^8`) into the eigenproblem: the
//! eigensolver's backward error `eps ||A||` then grows like `N^8` and the computed
//! Hopf eigenvalue degrades past N ~ 20 (the peers' error ~ N^6.7, spurious modes
//! with Re ~ 1e10). Here every matrix is an integral operator of norm O(1)
//! (`||J0||_2 = 0.098 .. 0.094`, `||J2||_2 = 0.35 .. 0.34` for N = 16 .. 200), so
//! nothing grows with `N`. We solve the
//! inverted standard problem `M u = mu u`, `M = A(sigma)^{-1} B`, `mu = 1/eta`
//! (`A` is `-(I + sigma J2)`, `J2` discretises a Volterra operator, so `A` is
//! invertible and well conditioned for moderate `sigma`): the leading eigenvalues
//! (small `|eta|`) are the *dominant* `mu`, which a backward-stable dense
//! eigensolver delivers with relative error ~ `eps * ||M|| / |mu|`, i.e. a few
//! `eps`, independent of `N`. (A real Hessenberg QR on `M` was measured as
//! accurate as QZ on the pencil `(A, B)`, and 1.6x (N = 16) to 3x (N = 100)
//! faster.)
//!
//! The row of `B` at `s = 0` is zero (`y(0) = 0`), so `M` has one exact zero
//! eigenvalue (`eta = infinity`, the constraint `y''''(0) + sigma y''(0) = 0`); it
//! is computed as ~ `eps ||M||` and is discarded as the smallest `|mu|`.
//!
//! # Accuracy (measured, release build)
//!
//! Relative error of the Hopf eigenvalue `i omega0` at `sigma0` against a
//! 40-digit characteristic-determinant solution (development only), from the
//! dense eigenvalues (`spectrum`) and from [`Method::eigenvalue_near`]:
//!
//! | N | 10 | 12 | 14 | 16 | 20 | 24 | 32 | 50 | 100 | 150 | 200 |
//! |---|---|---|---|---|---|---|---|---|---|---|---|
//! | dense | 1.2e-8 | 1.3e-10 | 9.5e-13 | 1.0e-14 | 3.7e-15 | 5.6e-15 | 2.6e-15 | 4.3e-15 | 2.2e-15 | 1.5e-15 | 1.1e-15 |
//! | near | 1.2e-8 | 1.3e-10 | 9.5e-13 | 6.3e-15 | 7.8e-16 | 5.9e-16 | 1.6e-16 | 6.4e-16 | 4.8e-16 | 3.3e-16 | 1.0e-15 |
//!
//! Geometric convergence to N ~ 16, then a flat floor of a few `eps` up to
//! N = 200 (the `sigma = 0` eigenvalue `-k1^4` behaves the same, <= 2e-15). The
//! floor is the dense eigensolver's backward error `~ p(N) eps ||M||`: here
//! `||M|| ~ |mu_1|` does not grow with `N` and the eigenvalue's condition number
//! is ~1.5, so the floor does not grow either. For a non-dominant eigenvalue
//! `eta_j` the absolute error of `mu_j` is the same `~ eps |mu_1|`, so its relative
//! error is `~ eps |eta_j / eta_1|` (e.g. 1e-13 for the second Hopf pair,
//! `|eta| ~ 1508`, at `sigma ~ 174.6`). `eigenvalue_near` removes that factor: its
//! two-sided Rayleigh quotient `w^H A v / w^H B v` on the pencil has a backward
//! error relative to `||A|| + |eta| ||B||`, giving ~1e-16 .. 1e-15 for any
//! eigenvalue of moderate condition.
//!
//! # Trusted eigenvalues (no spurious modes)
//!
//! `spectrum` reports an eigenvalue of the degree-`N` problem only if the same
//! construction at `N' = N - max(2, N/5)` has one within relative distance
//! [`AGREEMENT_TOL`], and only the longest *prefix* (in leading order) of such
//! eigenvalues, so an unresolved mode with a large real part ends the list
//! rather than leaving a hole in it. More than that prefix is
//! `Error::TooManyEigenvalues`.
//!
//! The test does not need the companion's whole spectrum: for a `count` up to
//! `FAST_CHECKS` (4) each leading fine eigenvalue `z` is confirmed by inverse iteration
//! on the companion pencil shifted to `z` itself (one small LU; a resolved `z` is
//! within ~1e-10 of a companion eigenvalue and far from the others, so one or two
//! sweeps reach the backward-error tolerance), the lower member of a pair by
//! symmetry; only a value not confirmed that way (an unresolved mode, or a
//! coalescing pair near an exceptional point) calls for the full companion
//! spectrum and the test above. A confirmation is a companion eigenvalue within
//! the tolerance, so the decisions are the full test's; checked on the four
//! problems, `0 <= sigma <= 200`, N = 16 .. 100 (`tests::measure_trust`).
//!
//! # Cost (issue 13)
//!
//! Nothing that depends only on `N` is rebuilt per call (the pencil's matrices and
//! their row-major copies are built once). `M = A(sigma)^{-1} B` is real for real
//! sigma and its eigenvalues come from a small real Hessenberg QR (private module `hqr`);
//! inverse iteration uses a small complex LU (`lu`) and reads its backward errors off the
//! solves (`iteration`).
//!
//! Measured (`benches/cheb_speed.rs`, criterion medians, 2 cores at load 3-5,
//! before / after in the same minutes): `spectrum(37.7, 2)` at N = 16 91 / 25 us;
//! `eigenvalue_near` at N = 16 from `1 + 190i` 43 / 15 us (7 sweeps from that guess,
//! 4 from a Newton prediction); `critical::polish_hopf` 104 / 36 us at N = 16 and
//! 138 / 79 us at N = 24; `spectrum(37.7, 8)` at N = 24 174 .. 209 / 83 .. 174 us
//! on the four problems.
//!
//! Since then (2026-12-23, AMD EPYC, 2 cores at load 4-4.5; criterion medians of
//! `benches/targets.rs`, the previous and this code's binaries alternately in the same
//! minutes): `M` is formed row-major by a real LU of its own (`lu::solve_real_in_place`)
//! instead of faer's LU, solve and copies, and the QR of `hqr` now serves up to N = 40
//! (so also N = 30, the companion at which `critical` estimates its errors), which
//! took `critical` over [0, 200] from 55 to 44 ms (x0.79, three alternations) and
//! `spectrum` at N = 16 from 41 to 36 us (x0.88); the QR is 73% of the scan's time now
//! (`perf record`). `eigenvalue_near` (18.3 to 17.4 us) and the Hopf polish (N = 16:
//! 41 to 39.5 us; N = 24: 80 us both) moved by x0.95 .. 1.0 (the two solves of a sweep
//! fused, same bits): their cost is the LUs and sweeps of the
//! iteration (4 sweeps and 2 LUs from `1 + 190i` at N = 16; residuals 1e-3, 1.5e-8,
//! 2.3e-13, then below `BACKWARD_TOL`: `tests::measure_dense_orders`).
//!
//! Fourth round (2026-12-23, same machine): the small kernels (both LUs, the solves,
//! the QR, the real-times-complex products) run a copy of themselves compiled for AVX2
//! when the CPU has it (private module `wide`: runtime dispatch of the same source;
//! no fused multiply-adds and no reassociation, so the same bits), and the QR's
//! bulge-chase updates run on row slices (same operations): `follower spectrum` and
//! `follower critical --method cheb` write byte-identical output (four problems,
//! N = 16 .. 60). Medians of `benches/cheb_speed.rs`, the previous and this code's
//! binaries alternately, three rounds at load 1.3, middle round: `spectrum(37.7, 2)` at
//! N = 16 40 / 32 us, `eigenvalue_near` 21 / 17 us, `polish_hopf` 52 / 39 us (N = 16)
//! and 105 / 77 us (N = 24), `spectrum(37.7, 8)` at N = 24 131 .. 141 / 98 .. 108 us on
//! the four problems; `follower critical --method cheb` 34 / 27 ms (`perf stat -r 15`,
//! three alternations). The row slices alone gave `spectrum` at N = 16 x0.9. A
//! `values_near` override that confirmed only the two values an exceptional-point step
//! asks for (x0.92 more on `critical`, the same values) was withdrawn: where the default
//! refuses because another of the leading `count` is unresolved (N = 8 .. 12 in
//! `follower verify`'s exceptional-point study) it went on, which changed that study's
//! messages. The third sweep's residual from `1 + 190i` (2.3e-13, just above
//! `BACKWARD_TOL`) is the vectors' own error, not rounding: it fell by 1.5e-5 from the
//! second, and `eta'`, first order in the vectors' error, would carry it; the
//! stopping rule was kept.
//!
//! Fifth round (2026-12-23, same machine, load 4.5-5.8 from the other builds): the
//! inverse and Rayleigh iterations keep their vectors as real and imaginary parts in
//! one buffer, and each runs as one AVX2-dispatched body (products, dots, norms and
//! normalisations on `f64` slices; the LU solves take and give the parts), as does
//! the build of `K = A - g B`'s parts; the LU's pivot search is a plain loop. Every
//! operation is `num_complex`'s in the same order: 6624 `eigenvalue_near` results
//! (four problems, N = 8 .. 60, 11 sigmas, guesses near and far) and the CLI's
//! `spectrum`/`critical --json` are bit-identical. Gain x0.94 on `eigenvalue_near`
//! (fastest of 3000 batches, old and new alternately: 9.9 .. 10.4 / 9.4 .. 9.6 us); the
//! criterion medians moved within their noise at that load. Per `perf record` the call
//! is now the small LU (two, ~35%), the fused solves (four sweeps, ~30%) and the
//! sweeps' vector work (~25%). Tried and dropped: elimination by pairs of columns
//! (same bits, 1.3x slower). `tests::measure_policies` compares shift policies against
//! shooting: switching at 1e-4 and refactoring down to 1e-8 finishes from `1 + 190i` in
//! 3 sweeps and 2 LUs (now 4 and 2) at the same accuracy, but over guesses 3e-2 .. 1e-9
//! off the leading values it costs ~12% more sweeps for ~7% fewer LUs and leaves more
//! guesses to the dense fallback, so `RAYLEIGH` was kept.
//!
//! Sixth round (2026-12-23, same machine, load 3.8-4.3; criterion `--quick` medians
//! of `benches/targets.rs`, the previous and this code's binaries alternated eight
//! times, min / median of the eight): the small LU keeps `1 / u_ii` in place of
//! `U`'s diagonal and the triangular solves multiply by it (a complex division per
//! row was their largest single cost), `K` is written in one pass into the LU's
//! storage, which is recycled (the second shift's LU reuses the first's, and a
//! thread-local spare serves the next call: no LU allocation in steady state), the
//! normalisations multiply by `1 / ||x||`, and the fixed start vector's products
//! `B v0`, `B^T v0` are built once per pencil (`RowMajor::start`, same bits).
//! `eigenvalue_near` 9.09 / 9.50 -> 7.94 / 8.23 us (x0.87), `polish_hopf` at N = 16
//! 17.2 / 17.9 -> 14.6 / 15.3 us (x0.85), at N = 24 33.1 / 34.5 -> 28.6 / 29.9 us
//! (x0.86); `spectrum` at N = 16 and `critical` over [0, 200] unchanged within the
//! noise (x1.01 and x1.00 .. 1.015; `critical` is the QR's). Bits move in the solves:
//! over 1392 `eigenvalue_near` results against shooting (`tests/cheb_accuracy.rs`,
//! `near_and_polish_against_shooting`: four problems, N = 16 .. 64, sigma 0 .. 1000,
//! guesses 3e-2 .. 1e-9 off) the largest and median errors of `eta` and `eta'` are
//! those of before to two digits, and the Hopf polish stays at 2e-16 .. 6e-16 in
//! sigma0 at N = 24 .. 64. The sweeps are unchanged (4 sweeps and 2 LUs from
//! `1 + 190i`, residuals 1.1e-3, 1.5e-8, 2.3e-13). Tried and dropped: rows padded to a
//! multiple of four with `L` and `U` apart (zeros outside their triangles, so every
//! loop runs whole 4-wide chunks): the solves gained ~0.4 us a call but the
//! factorisation lost more (the longer rows, the extraction, and LLVM's alias checks
//! on the separate parts), x1.04 overall.
//!
//! Eighth round (2026-12-24, same machine; old and new builds alternated, best batch
//! mean of 10 x 5000 calls, the minimum over 10 alternations): the shift moves only
//! after a sweep at the current one has lowered the backward error and the two-sided
//! correction agrees with the right vector's own to 10% (`ShiftPolicy::after_decrease`;
//! `tests::eigenvalue_near_from_a_few_percent_off_returns_the_nearest`: the old rule
//! returned another eigenvalue than the nearest in 135 of its guesses), the converged iteration hands the quotient its
//! `w^H B v` (one matrix product fewer), and each sweep forms `B x` and `B^T y` in one
//! pass over `B` (the same operations in the same order: 1416 `eigenvalue_near`
//! results, four problems, N = 16 .. 40, seven sigmas, guesses cold and 3e-2 .. 1e-9
//! off, bit-identical with and without it). From `1 + 190i`: residuals 1.1e-3, 4.2e-6,
//! then done, 3 sweeps and 2 LUs (before: 1.1e-3, 1.5e-8, 2.3e-13, done, 4 and 2);
//! `eigenvalue_near` 8.3 .. 8.8 -> 6.9 .. 7.6 us (x0.83 .. 0.86 in three alternations),
//! `polish_hopf` at N = 16 15.7 -> 14.4 us (x0.92). Over `tests::measure_policies`' guesses it costs fewer LUs and a few more
//! sweeps (clamped/tip N = 16: 153 LUs and 431 sweeps against 197 and 391; at
//! 1.3 us an LU and 1.0 us a sweep 2-5% less on each problem), with the same largest
//! errors of `eta` against shooting and the same failures to the dense fallback; the
//! largest error of `eta'` at N = 24 is 8.1e-12 against 1.6e-12 (sigma = 20, 0.05 from
//! the exceptional point, where `|w^H B v| ~ 3e-4` and `eta'` is that ill-conditioned;
//! both at the same backward error). The rule is for robustness first (the test
//! above): a residual below 1e-2 after one sweep can still be a mixture of modes,
//! whose two-sided quotient is far off for the non-normal high modes. Tried and
//! dropped: eliminating `B`'s zero row and one unknown (column pivoting on the
//! constraint row of `A`, order 16 at N = 16): x0.94 instead of x0.87, because the
//! LU at order 16 cost what it costs at 17 (1.3 us) and building the reduced pencil
//! and its start products per call (~0.5 us) ate the smaller solves' gain.
//!
//! Ninth round (2026-12-24, a NumPy model of the same pencil, N = 16, counting
//! factorisations and solves, not timing): one LU at the guess and a two-sided
//! Krylov space (`K^{-1} B` on the right, `K^{-H} B^T` on the left, each with its
//! conjugate, since a real pencil's conjugate mode is the nearest competitor of a
//! complex one), the eigenvalue taken from the projected pencil, reaches the backward
//! tolerance from `1 + 190i` in 3 solves and 1 LU (against 3 sweeps and 2 LUs here);
//! over 120 guesses (six leading values at five sigmas, 3e-2 .. 1e-9 off) it takes
//! 120 LUs and 360 solves against this iteration's 165 and 420, which at 1.4 us an LU,
//! 1.0 us a sweep and ~0.4 us for the projection's products and small eigenproblem is
//! the same cost. Not built: it would gain only on cold guesses, and not reach 5 us
//! there (~5.6 us modelled). The kernels' own limits are in the private `lu` module.

mod hqr;
mod iteration;
mod lu;
mod wide;

use iteration::Sides;

use super::{validate_count, Convergence, Method, Tracked};
use crate::problem::{finite, max_real_part, validate_sigma, Base, Error, Load, Problem, Result};
use crate::spectrum::{sort_leading, Spectrum};
use faer::linalg::solvers::Solve;
use faer::Mat;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Default polynomial degree `N` (`N + 1` Lobatto points). The Hopf eigenvalue
/// alone reaches the floor at N = 16 (1e-14 dense, 6e-15 by `eigenvalue_near`),
/// but there only 4 eigenvalues pass the agreement test at `sigma0`. N = 24 is
/// the smallest N with margin for the paper's range: at least 8 trusted
/// eigenvalues at every `sigma` in `[0, 200]` (N = 21..23 give 6 or 7), and the
/// second Hopf pair (`sigma ~ 174.6`) at 6e-14. Cost: see the module's `# Cost`.
pub const DEFAULT_N: usize = 24;

/// Smallest accepted `N`. The construction itself works for any `N >= 1`, but
/// `spectrum` needs the companion `N' = N - 2` to resolve at least the leading
/// mode: at N = 8 (N' = 6) one eigenvalue is trusted at `sigma = 0`.
pub const MIN_N: usize = 8;

/// Largest accepted `N`: dense `O(N^3)` work (31 ms per spectrum at N = 200,
/// so seconds at 1000) and nothing to gain past the floor, reached at N ~ 16.
pub const MAX_N: usize = 1000;

/// Relative agreement between resolutions `N` and `N'` required to trust an
/// eigenvalue. Resolved eigenvalues agree to the floor (few eps relative for the
/// leading ones, `eps |eta_j / eta_1|` for higher ones) except near an
/// exceptional point, where two eigenvalues coalesce into a Jordan block and the
/// error is `O(sqrt(eps))` ~ 1e-8 times a modest constant (measured up to ~1e-7 at
/// sigma = 20.0509536, N = 24 .. 150); 1e-6 admits those. An unresolved mode's
/// disagreement falls geometrically as N grows, so the threshold mainly decides
/// at which N it joins the trusted list: a trusted value is verified to 1e-6 and,
/// converging geometrically, is in practice far more accurate (<= 2e-9 relative
/// to N = 200 over the paper's range).
pub const AGREEMENT_TOL: f64 = 1e-6;

/// Relative gap below which two eigenvalues are treated as a coalescing pair
/// (distance from an exceptional point `|sigma - sigma_ep|` ~ 1e-6 relative):
/// such a pair is trusted if its mean agrees between resolutions to
/// `1e-3 AGREEMENT_TOL` (the mean of a Jordan pair is `O(eps)` conditioned).
const CLUSTER_GAP: f64 = 1e-3;

/// Inverse-iteration sweeps from the caller's guess before falling back to a
/// full eigendecomposition (convergence factor |eta1-g|/|eta2-g| <= 0.6 suffices).
const MAX_SWEEPS: usize = 60;

/// `eigenvalue_near`'s shift updates (see [`iteration::ShiftPolicy`]). A new LU costs
/// about two sweeps at N = 16 and three at N = 24 (`tests::measure_rayleigh`), so the
/// shift moves only while the backward error is above 1e-6: from there a fixed shift
/// within ~1e-6 of the eigenvalue gains >= 6 digits a sweep and finishes in two.
/// Measured with the bound at 1e-9 instead (N = 16 .. 40, paper's problem): from the
/// cold guess `1 + 190i` 3 sweeps and 3 LUs (fixed shift: 6 sweeps), from a guess
/// 1e-5 off 2 and 2 (fixed: 3 sweeps), from 1e-9 off 2 and 1 (fixed: 2); 1e-6 was
/// chosen to keep the fixed shift in the middle case (not re-measured). The shift moves
/// only after a sweep at the current one has lowered the backward error (eighth round,
/// in the module's `# Cost`).
const RAYLEIGH: iteration::ShiftPolicy = iteration::ShiftPolicy {
    switch_below: 1e-2,
    refactor_above: 1e-6,
    after_decrease: true,
};

/// Backward-error tolerance of inverse iteration, relative to
/// `||A||_F + |eta| ||B||_F`: a few hundred `eps` (LU backward error ~ N eps).
const BACKWARD_TOL: f64 = 1e-13;

/// Up to this many trusted values asked for (`spectrum`'s `count`), the trust test
/// confirms each by inverse iteration on the companion (one LU each, conjugates
/// free); beyond, one dense companion eigensolve is cheaper. Measured
/// (`cheb::tests::time_parts`, fastest of 301, N = 16 .. 24, sigma = 5, 37.7, 150):
/// count 2 takes 0.6 .. 0.75 of the dense companion's time, count 4 0.75 .. 1.0,
/// count 6 1.0 .. 1.5, count 8 1.1 .. 1.5.
const FAST_CHECKS: usize = 4;

/// Inverse-iteration sweeps of a companion confirmation (see
/// [`Chebyshev::companion_confirms`]; 1 or 2 are used when it succeeds).
const COMPANION_SWEEPS: usize = 6;

/// The pinned base's shift beyond twice the numerical-range bound (see [`Pencil::shift`]).
const PINNED_SHIFT: f64 = 100.0;

/// The pencil `(A(sigma), B)` of one resolution and problem.
#[derive(Debug, Clone)]
struct Pencil {
    n: usize,
    /// `A0` of a pinned base, `-[H, 0]` (see [`pinned_basis`]); `None` for a
    /// clamped base, whose `A0 = -I`.
    a0: Option<Mat<f64>>,
    /// `B`: nodal `y''''` -> nodal `y` (row `s = 0` exactly zero); for a pinned
    /// base `[J0 H, s]`.
    j0: Mat<f64>,
    /// `-A1 = diag(a(s_j)) J2`: nodal `y''''` -> nodal `a y''` (row `s = 1`
    /// exactly zero); for a pinned base `[diag(a) J2 H, 0]`.
    j2: Mat<f64>,
    /// `||B||_F`, `||J2||_F` for backward-error tests.
    j0_norm: f64,
    j2_norm: f64,
    /// Row-major copies of `j0`, `j2` and `a0` for the small loops of inverse
    /// iteration (built once: nothing here depends on sigma).
    rows: RowMajor,
}

/// Row-major `B`, `-A1` and (pinned) `A0`, `(N + 1)^2` entries each.
#[derive(Debug, Clone)]
struct RowMajor {
    j0: Vec<f64>,
    j2: Vec<f64>,
    a0: Option<Vec<f64>>,
    /// The iterations' fixed start vector `v0` and its products, `[re v0 | im v0 |
    /// B v0 (re, im) | B^T v0 (re, im)]`, `N + 1` each (see
    /// [`iteration::start_parts`]; built once, as the iterations built them per call).
    start: Vec<f64>,
}

fn row_major(x: &Mat<f64>) -> Vec<f64> {
    (0..x.nrows())
        .flat_map(|i| (0..x.ncols()).map(move |j| x[(i, j)]))
        .collect()
}

/// `cos(pi m / n)`, with `m` reduced mod `2n` so the argument stays in `[0, 2 pi)`.
fn cos_pi_frac(m: usize, n: usize) -> f64 {
    let m = m % (2 * n);
    (PI * m as f64 / n as f64).cos()
}

/// Antiderivative in `s` (`ds = dx/2`) of Chebyshev series in `x` stored as the
/// rows of `a` (one series per column); constant term left zero:
/// `b_k = (c_{k-1} a_{k-1} - a_{k+1}) / (4k)`, `c_0 = 2`, `c_k = 1` otherwise.
fn integrate(a: &Mat<f64>) -> Mat<f64> {
    let (l, m) = (a.nrows(), a.ncols());
    let get = |k: usize, col: usize| if k < l { a[(k, col)] } else { 0.0 };
    Mat::from_fn(l + 1, m, |k, col| {
        if k == 0 {
            0.0
        } else {
            let c = if k == 1 { 2.0 } else { 1.0 };
            (c * get(k - 1, col) - get(k + 1, col)) / (4.0 * k as f64)
        }
    })
}

/// Sets the constant terms so that each series vanishes at `x = +1` (`s = 1`) or
/// at `x = -1` (`s = 0`), using `T_k(1) = 1`, `T_k(-1) = (-1)^k`.
fn vanish_at(b: &mut Mat<f64>, plus_one: bool) {
    for col in 0..b.ncols() {
        let value: f64 = (0..b.nrows())
            .map(|k| {
                if plus_one || k % 2 == 0 {
                    b[(k, col)]
                } else {
                    -b[(k, col)]
                }
            })
            .sum();
        b[(0, col)] -= value;
    }
}

/// Values at the `n + 1` Lobatto points of the series stored in `c`.
fn evaluate(c: &Mat<f64>, n: usize) -> Mat<f64> {
    let t = Mat::from_fn(n + 1, c.nrows(), |j, k| cos_pi_frac(j * k, n));
    &t * c
}

/// `s_j = (1 + x_j)/2` at the Lobatto point `x_j = cos(pi j / N)`.
fn node_s(j: usize, n: usize) -> f64 {
    0.5 * (1.0 + cos_pi_frac(j, n))
}

/// An orthonormal basis of the pinned base's admissible `u`, `{u : r^T u = 0}`
/// (`r` the row of `y''(0)`), as the columns `!= p` of the Householder reflector
/// `H = I - 2 v v^T / v^T v`, `v = r + sign(r_p) ||r|| e_p` with `p` the largest
/// `|r_p|` (then `H r = -sign(r_p) ||r|| e_p`, so the other columns are
/// orthogonal to `r`). Column `p` is given to the slope `c`.
struct PinnedBasis {
    v: Vec<f64>,
    /// `2 / v^T v`.
    beta: f64,
    p: usize,
}

fn pinned_basis(r: &[f64], n: usize) -> PinnedBasis {
    let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
    let p = (0..=n).max_by(|&i, &j| r[i].abs().total_cmp(&r[j].abs())).unwrap_or(0);
    let mut v = r.to_vec();
    v[p] += r[p].signum() * norm;
    let beta = 2.0 / v.iter().map(|x| x * x).sum::<f64>();
    PinnedBasis { v, beta, p }
}

impl PinnedBasis {
    /// `X H` with column `p` replaced by the slope's column: `s_j` if
    /// `slope_in` is `Some(n)` (in `B`: `y = c s + ...`), else zero (`A` does not
    /// see `c`: `L s = 0`).
    fn apply(&self, x: &Mat<f64>, slope_in: Option<usize>) -> Mat<f64> {
        let xv: Vec<f64> = (0..x.nrows())
            .map(|i| (0..x.ncols()).map(|j| x[(i, j)] * self.v[j]).sum())
            .collect();
        Mat::from_fn(x.nrows(), x.ncols(), |i, j| {
            if j == self.p {
                slope_in.map_or(0.0, |n| node_s(i, n))
            } else {
                x[(i, j)] - self.beta * xv[i] * self.v[j]
            }
        })
    }
}

impl Pencil {
    fn new(problem: Problem, n: usize) -> Pencil {
        // Nodal values -> coefficients: a_k = 2/(N c_k) sum_j u_j cos(pi jk/N) / c_j,
        // c_0 = c_N = 2, else 1.
        let weight = |i: usize| if i == 0 || i == n { 2.0 } else { 1.0 };
        let a = Mat::from_fn(n + 1, n + 1, |k, j| {
            2.0 / (n as f64 * weight(k) * weight(j)) * cos_pi_frac(j * k, n)
        });
        let mut c3 = integrate(&a); // y''' = -int_s^1 u
        vanish_at(&mut c3, true);
        let mut c2 = integrate(&c3); // y'' = -int_s^1 y'''
        vanish_at(&mut c2, true);
        let mut c1 = integrate(&c2); // y' = int_0^s y'' (+ c, pinned)
        vanish_at(&mut c1, false);
        let mut c0 = integrate(&c1); // y = int_0^s y' (+ c s, pinned)
        vanish_at(&mut c0, false);
        let mut j2 = evaluate(&c2, n);
        let mut j0 = evaluate(&c0, n);
        // The boundary values are zero by construction; make them exactly zero
        // (x_0 = 1 is s = 1, x_N = -1 is s = 0).
        for col in 0..=n {
            j2[(0, col)] = 0.0;
            j0[(n, col)] = 0.0;
        }
        // y''(0) = int_0^1 t u(t) dt: the row of J2 at s = 0, before any weighting
        // (a(0) = 1 for both loads anyway).
        let constraint: Vec<f64> = (0..=n).map(|col| j2[(n, col)]).collect();
        if problem.load != Load::Tip {
            for i in 0..=n {
                let tension = problem.tension(node_s(i, n));
                for col in 0..=n {
                    j2[(i, col)] *= tension;
                }
            }
        }
        let mut a0 = None;
        if problem.base == Base::Pinned {
            let basis = pinned_basis(&constraint, n);
            j0 = basis.apply(&j0, Some(n));
            j2 = basis.apply(&j2, None);
            a0 = Some(basis.apply(
                &Mat::from_fn(n + 1, n + 1, |i, j| if i == j { -1.0 } else { 0.0 }),
                None,
            ));
        }
        let (j0_norm, j2_norm) = (j0.norm_l2(), j2.norm_l2());
        let j0_rows = row_major(&j0);
        let rows = RowMajor {
            start: iteration::start_parts(&j0_rows, n + 1),
            j0: j0_rows,
            j2: row_major(&j2),
            a0: a0.as_ref().map(row_major),
        };
        Pencil {
            n,
            a0,
            j0,
            j2,
            j0_norm,
            j2_norm,
            rows,
        }
    }

    /// `A(sigma) = A0 + sigma A1`: `-I - sigma J2` (clamped), `-[H, 0] - sigma
    /// [J2 H, 0]` (pinned).
    fn a(&self, sigma: f64) -> Mat<f64> {
        let m = self.n + 1;
        match &self.a0 {
            None => Mat::from_fn(m, m, |i, j| {
                let identity = if i == j { 1.0 } else { 0.0 };
                -identity - sigma * self.j2[(i, j)]
            }),
            Some(a0) => Mat::from_fn(m, m, |i, j| a0[(i, j)] - sigma * self.j2[(i, j)]),
        }
    }

    /// The real shift `tau` of the inverted problem `M = (A - tau B)^{-1} B`:
    /// 0 for a clamped base (`A` is invertible: no eigenvalue of a clamped
    /// filament is 0), `sigma^2/2 + PINNED_SHIFT` for a pinned one, which has
    /// `eta = 0` for every sigma and real eigenvalues crossing 0 (see the module
    /// documentation).
    fn shift(&self, sigma: f64) -> f64 {
        if self.a0.is_some() {
            2.0 * max_real_part(sigma) + PINNED_SHIFT
        } else {
            0.0
        }
    }

    /// All `N` finite eigenvalues `eta = tau + 1/mu` of `M = (A - tau B)^{-1} B`,
    /// unsorted (the exact zero `mu` from the `s = 0` row is dropped as the
    /// smallest `|mu|`); the rigid `eta = 0` among them for a pinned base. `M` is
    /// real for real sigma; up to [`hqr::SMALL`] rows its eigenvalues come from
    /// [`hqr`], above from faer.
    fn eigenvalues(&self, sigma: f64) -> Result<Vec<C64>> {
        self.eigenvalues_by(sigma, self.n < hqr::SMALL)
    }

    /// [`Pencil::eigenvalues`] by this module's own LU and QR (`own`) or by faer's.
    fn eigenvalues_by(&self, sigma: f64, own: bool) -> Result<Vec<C64>> {
        let tau = self.shift(sigma);
        let rows = self.n + 1;
        let failed =
            |e: String| Error::LinearAlgebra(format!("cheb: dense eigenvalues of A^-1 B at N = {}: {e}", self.n));
        let mut mu = if own {
            // Row-major throughout: `K = A - tau B` entry by entry as `a` builds it, then
            // `M = K^{-1} B` by `lu::solve_real_in_place`, then the QR.
            let r = &self.rows;
            let mut k: Vec<f64> = match &r.a0 {
                None => r.j2.iter().map(|j| -0.0 - sigma * j).collect(),
                Some(a0) => a0.iter().zip(&r.j2).map(|(a, j)| a - sigma * j).collect(),
            };
            if r.a0.is_none() {
                for i in 0..rows {
                    k[i * (rows + 1)] = -1.0 - sigma * r.j2[i * (rows + 1)];
                }
            }
            if tau != 0.0 {
                k.iter_mut().zip(&r.j0).for_each(|(k, j)| *k -= tau * j);
            }
            let mut m = r.j0.clone();
            if !lu::solve_real_in_place(rows, &mut k, &mut m) {
                return Err(Error::LinearAlgebra(format!(
                    "cheb: singular A^-1 B at N = {}, sigma = {sigma}",
                    self.n
                )));
            }
            hqr::eigenvalues(rows, &mut m).ok_or_else(|| failed("QR iteration did not converge".into()))?
        } else {
            let mut a = self.a(sigma);
            if tau != 0.0 {
                a -= Mat::from_fn(a.nrows(), a.ncols(), |i, j| tau * self.j0[(i, j)]);
            }
            let m = a.partial_piv_lu().solve(&self.j0);
            m.eigenvalues().map_err(|e| failed(format!("{e:?}")))?
        };
        let smallest = (0..mu.len())
            .min_by(|&i, &j| mu[i].norm().total_cmp(&mu[j].norm()))
            .ok_or_else(|| Error::LinearAlgebra("cheb: empty spectrum".into()))?;
        mu.swap_remove(smallest);
        let eta: Vec<C64> = if tau == 0.0 {
            mu.into_iter().map(|z| z.inv()).collect()
        } else {
            mu.into_iter().map(|z| z.inv() + tau).collect()
        };
        if eta.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return Err(Error::LinearAlgebra(format!(
                "cheb: singular A^-1 B at N = {}, sigma = {sigma}",
                self.n
            )));
        }
        Ok(eta)
    }
}

/// Chebyshev–Lobatto collocation of degree `N` (see the module documentation).
#[derive(Debug, Clone)]
pub struct Chebyshev {
    problem: Problem,
    n: usize,
    fine: Pencil,
    /// The companion resolution `N' = N - max(2, N/5)` for the agreement test, built on
    /// first use: a polish (`eigenvalue_near` only) never needs it, and the
    /// work-precision study times the build with the polish.
    coarse: std::sync::OnceLock<Pencil>,
}

impl Chebyshev {
    /// The method for the paper's problem at degree `n` (`n + 1` Lobatto points),
    /// `MIN_N <= n <= MAX_N`.
    pub fn new(n: usize) -> Result<Self> {
        Self::for_problem(Problem::PAPER, n)
    }

    /// The method for `problem` at degree `n`.
    pub fn for_problem(problem: Problem, n: usize) -> Result<Self> {
        if !(MIN_N..=MAX_N).contains(&n) {
            return Err(Error::InvalidResolution {
                method: "cheb",
                n,
                reason: format!(
                    "must lie in [{MIN_N}, {MAX_N}]: below, the agreement test at N - 2 cannot \
                     resolve a mode; above, dense O(N^3) work with nothing to gain past the floor \
                     (reached at N ~ 16)"
                ),
            });
        }
        Ok(Chebyshev {
            problem,
            n,
            fine: Pencil::new(problem, n),
            coarse: std::sync::OnceLock::new(),
        })
    }

    /// The companion pencil at `N'`, built on first use.
    fn coarse(&self) -> &Pencil {
        self.coarse
            .get_or_init(|| Pencil::new(self.problem, Self::companion(self.n)))
    }

    /// `N' = N - max(2, N/5)`.
    fn companion(n: usize) -> usize {
        n - (n / 5).max(2)
    }

    /// The trusted eigenvalues at `sigma`, sorted by [`sort_leading`].
    ///
    /// An eigenvalue `eta` at `N` *agrees* if some `eta'` at `N'` has
    /// `|eta - eta'| <= AGREEMENT_TOL * max(|eta|, 1)`. With geometric convergence
    /// the difference bounds the error at `N'`, and the error at `N` is smaller
    /// still, so every reported eigenvalue is verified to `AGREEMENT_TOL` (and in
    /// practice lies at the floor). Trusted = the longest *prefix* of agreeing
    /// eigenvalues in leading order: an unresolved mode with a large real part
    /// (at large `sigma` the leading pair has the largest `|eta|`) stops the list
    /// instead of being skipped, so the list never has a hole. A true eigenvalue
    /// missing from the discrete spectrum altogether would have a wavenumber `k`
    /// beyond the grid's, hence `Re eta ~ -(k^4 - sigma k^2)` far below the list.
    /// Checked against N = 200 on `0 <= sigma <= 200` (step 0.5) for
    /// N = 16, 20, 24, 40, 100: every trusted list is the leading part of the
    /// N = 200 one (worst relative difference 2e-9).
    ///
    /// At most the first `limit` trusted values are looked for (the prefix is the
    /// same whatever `limit`); a shorter list means the next one failed. Each fine
    /// eigenvalue `z` is first checked by inverse iteration on the companion pencil
    /// shifted to `z` ([`Chebyshev::companion_confirms`]); a value it cannot confirm
    /// (and, from then on, every value) is judged by the full companion spectrum as
    /// described above, so the decisions are those of the full test: a confirmation
    /// is an eigenvalue of the companion within the tolerance, and the full test
    /// accepts whenever such an eigenvalue exists.
    fn trusted(&self, sigma: f64, limit: usize) -> Result<Vec<C64>> {
        self.trusted_by(sigma, limit, limit > FAST_CHECKS)
    }

    /// [`Chebyshev::trusted`], with the whole companion spectrum from the start if
    /// `dense_companion` (the same decisions; only the cost differs).
    fn trusted_by(&self, sigma: f64, limit: usize, dense_companion: bool) -> Result<Vec<C64>> {
        // Past N ~ 300 rounding leaves a few discrete eigenvalues with a real part above
        // what L allows; leading the sort, they stopped the trusted prefix at 0 (the
        // atlas: "resolves only 0" at N = 300-500 while eta_1 agreed to 2e-15).
        let bound = crate::problem::max_real_part(sigma);
        let admissible = |z: &C64| z.re <= bound + 1e-8 * bound.max(1.0);
        let fine: Vec<C64> = self.fine.eigenvalues(sigma)?.into_iter().filter(admissible).collect();
        let sorted = sort_leading(fine.clone());
        // Values near 0 of a pinned base carry the shifted problem's absolute rounding
        // (~ eps tau, amplified next to a real crossing, where 0 is a Jordan block):
        // they are measured against tau, as the rigid mode is against the spectrum's
        // scale. A clamped base has tau = 0: max(|z|, 1) as always.
        let floor = self.fine.shift(sigma).max(1.0);
        let companion_spectrum = || -> Result<Vec<C64>> {
            Ok(self
                .coarse()
                .eigenvalues(sigma)?
                .into_iter()
                .filter(admissible)
                .collect())
        };
        let mut coarse: Option<Vec<C64>> = None;
        if dense_companion {
            coarse = Some(companion_spectrum()?);
        }
        let mut trusted = Vec::with_capacity(limit.min(sorted.len()));
        for (i, z) in sorted.iter().enumerate() {
            if trusted.len() == limit {
                break;
            }
            let scale = z.norm().max(floor);
            // The lower member of a pair whose upper member (just before it) passed:
            // real pencils, so the companion spectrum is closed under conjugation too.
            let mirror = z.im < 0.0 && i > 0 && sorted[i - 1] == z.conj();
            let confirmed = mirror || (coarse.is_none() && self.companion_confirms(sigma, *z, scale, &admissible));
            if !confirmed {
                if coarse.is_none() {
                    coarse = Some(companion_spectrum()?);
                }
                if !agrees_with_companion(*z, scale, &fine, coarse.as_deref().unwrap_or_default()) {
                    break;
                }
            }
            trusted.push(*z);
        }
        Ok(trusted)
    }

    /// Whether inverse iteration on the companion pencil, shifted to the fine
    /// eigenvalue `z`, converges (backward error [`BACKWARD_TOL`]) within
    /// [`COMPANION_SWEEPS`] to an admissible eigenvalue within
    /// `AGREEMENT_TOL * scale` of `z`. When the companion has an eigenvalue that
    /// close and the next one is farther by more than a factor ~10, each sweep
    /// gains that factor; a resolved value agrees to ~1e-10 or better while the
    /// nearest other eigenvalue is at relative distance >= 1e-3 (outside
    /// [`CLUSTER_GAP`]), so one or two sweeps suffice.
    fn companion_confirms(&self, sigma: f64, z: C64, scale: f64, admissible: &dyn Fn(&C64) -> bool) -> bool {
        match self
            .coarse()
            .inverse_iteration(sigma, z, COMPANION_SWEEPS, Sides::Right, 1)
        {
            Ok(Ok(t)) => admissible(&t.eta) && (z - t.eta).norm() <= AGREEMENT_TOL * scale,
            _ => false,
        }
    }
}

/// The full agreement test of one fine eigenvalue `z` against the whole companion
/// spectrum `coarse` (see [`Chebyshev::trusted`]); `fine` is the whole fine spectrum.
fn agrees_with_companion(z: C64, scale: f64, fine: &[C64], coarse: &[C64]) -> bool {
    // The first two of `list` as a stable sort by distance from `z` orders them (ties
    // to the earlier entry), by one pass instead of a sort.
    let nearest_two = |z: C64, list: &[C64]| -> Option<(C64, C64)> {
        let mut first: Option<(f64, C64)> = None;
        let mut second: Option<(f64, C64)> = None;
        for &c in list {
            let d = (c - z).norm();
            if first.is_none_or(|(b, _)| d.total_cmp(&b).is_lt()) {
                second = first;
                first = Some((d, c));
            } else if second.is_none_or(|(b, _)| d.total_cmp(&b).is_lt()) {
                second = Some((d, c));
            }
        }
        first.map(|(_, c0)| (c0, second.map_or(c0, |(_, c1)| c1)))
    };
    let Some((c0, c1)) = nearest_two(z, coarse) else {
        return false;
    };
    if (z - c0).norm() <= AGREEMENT_TOL * scale {
        return true;
    }
    // Near an exceptional point each member of the coalescing pair is only
    // O(sqrt eps) accurate, but the pair's mean is O(eps) accurate: accept a
    // close pair whose mean agrees with the coarse pair's mean.
    let Some((_, partner)) = nearest_two(z, fine) else {
        return false;
    };
    let close = (z - partner).norm() <= CLUSTER_GAP * scale && (c0 - c1).norm() <= CLUSTER_GAP * scale;
    close && (0.5 * (z + partner) - 0.5 * (c0 + c1)).norm() <= AGREEMENT_TOL * 1e-3 * scale
}

impl Method for Chebyshev {
    fn problem(&self) -> Problem {
        self.problem
    }

    fn name(&self) -> &'static str {
        "cheb"
    }
    fn resolution(&self) -> Option<usize> {
        Some(self.n)
    }
    fn convergence(&self) -> Convergence {
        Convergence::Geometric
    }

    /// The `count` leading trusted eigenvalues (see the module documentation);
    /// `Error::TooManyEigenvalues` if fewer are trusted.
    fn spectrum(&self, sigma: f64, count: usize) -> Result<Spectrum> {
        validate_sigma(sigma)?;
        if count == 0 {
            // The count is checked before any work.
            validate_count("cheb", 0, 0)?;
        }
        let trusted = self.trusted(sigma, count)?;
        validate_count("cheb", count, trusted.len())?;
        Ok(Spectrum::new(self.problem, sigma, "cheb", Some(self.n), trusted, count))
    }

    /// Two-sided Rayleigh-quotient iteration from `guess` (fast path, the Newton use:
    /// `Pencil::rayleigh_iteration` with `RAYLEIGH`; the shift moves only once the
    /// iteration is dominated by one eigenvector, the one inverse iteration at
    /// `guess` converges to); if that does not converge in 60 sweeps (guess nearly
    /// equidistant from two eigenvalues, e.g. a real guess and a conjugate pair) the
    /// nearest eigenvalue is taken from the full spectrum (ties: the `im >= 0`
    /// member) and refined by inverse iteration.
    /// Then `eta = w^H A v / w^H B v` (two-sided Rayleigh quotient) and
    /// `eta' = w^H A1 v / w^H B v` with `A1 = -J2`: differentiate `A v = eta B v`
    /// and multiply by the left eigenvector, `w^H (A - eta B) = 0`.
    fn eigenvalue_near(&self, sigma: f64, guess: C64) -> Result<Tracked> {
        validate_sigma(sigma)?;
        finite("guess (real part)", guess.re)?;
        finite("guess (imaginary part)", guess.im)?;
        let p = &self.fine;
        // Fast path; a singular `A - g B` means `guess` (or a quotient) is an
        // eigenvalue to roundoff, which the fallback handles.
        let mut outcome = p
            .rayleigh_iteration(sigma, guess, MAX_SWEEPS, RAYLEIGH)
            .unwrap_or(Err(f64::INFINITY));
        let mut start = guess;
        if outcome.is_err() {
            let nearest = crate::spectrum::nearest_to(p.eigenvalues(sigma)?, guess)
                .ok_or_else(|| Error::LinearAlgebra("cheb: empty spectrum".into()))?;
            // Just off the eigenvalue (relative 1e-10, far inside its isolation
            // from the others) so that the LU is not exactly singular.
            start = nearest + C64::new(1e-10, 1e-10) * nearest.norm().max(1.0);
            outcome = p.inverse_iteration(sigma, start, MAX_SWEEPS, Sides::Both, 2)?;
        }
        let iteration::Triple { v, w, quotient, .. } = outcome.map_err(|residual| Error::NoConvergence {
            what: format!("cheb two-sided inverse iteration (N = {}, sigma = {sigma})", self.n),
            iterations: MAX_SWEEPS,
            residual,
            start: format!("{start}"),
        })?;
        let (wbv, wav, wj2v) = quotient.unwrap_or_else(|| p.quotient_dots(sigma, &v, &w));
        if wbv.norm() <= 1e3 * f64::EPSILON * p.j0_norm {
            return Err(Error::LinearAlgebra(format!(
                "cheb: w^H B v = {wbv:e} at sigma = {sigma}: defective eigenvalue (exceptional point), \
                 d eta/d sigma is unbounded"
            )));
        }
        let eta = wav / wbv;
        let deta_dsigma = -wj2v / wbv;
        Ok(Tracked { eta, deta_dsigma })
    }

    fn with_resolution(&self, n: usize) -> Result<Box<dyn Method>> {
        Ok(Box::new(Chebyshev::for_problem(self.problem, n)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Roots of the clamped-free frequency equation `1 + cos k cosh k = 0`,
    /// written `cos k + 1/cosh k = 0`, by bisection on `[(j-1) pi, j pi]`.
    fn beam_k(j: usize) -> f64 {
        let f = |k: f64| k.cos() + 1.0 / k.cosh();
        let (mut lo, mut hi) = ((j - 1) as f64 * PI, j as f64 * PI);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if (f(mid) > 0.0) == (f(lo) > 0.0) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    fn beam_eta(j: usize) -> f64 {
        -beam_k(j).powi(4)
    }

    fn rel(a: C64, b: C64) -> f64 {
        (a - b).norm() / b.norm()
    }

    /// Raw discrete eigenvalue nearest `target` (no trust filter).
    fn raw_nearest(n: usize, sigma: f64, target: C64) -> C64 {
        Pencil::new(Problem::PAPER, n)
            .eigenvalues(sigma)
            .unwrap()
            .into_iter()
            .min_by(|a, b| (a - target).norm().total_cmp(&(b - target).norm()))
            .unwrap()
    }

    #[test]
    fn sigma_zero_reproduces_minus_k4_for_the_first_four_modes() {
        let c = Chebyshev::new(DEFAULT_N).unwrap();
        let s = c.spectrum(0.0, 4).unwrap();
        assert_eq!(s.eigenvalues.len(), 4);
        for (j, z) in s.eigenvalues.iter().enumerate() {
            let exact = C64::new(beam_eta(j + 1), 0.0);
            assert_eq!(z.im, 0.0, "mode {} should be real: {z}", j + 1);
            assert!(rel(*z, exact) < 1e-12, "mode {}: {z} vs {exact}", j + 1);
            let near = c.eigenvalue_near(0.0, exact * 1.01).unwrap();
            assert!(rel(near.eta, exact) < 1e-12, "near, mode {}: {}", j + 1, near.eta);
        }
    }

    /// Geometric decay, then a flat floor. Floor bound for mode `j`:
    /// `1e-13 * |eta_j / eta_1|` (1e-13 ~ 450 eps). The dense eigensolver's
    /// backward error is `p(N) eps ||M||` with `p(N)` a modest polynomial; here
    /// `||M|| ~ |mu_1| = 1/|eta_1|` independently of N (integral operators) and
    /// the condition number is ~1 (self-adjoint at sigma = 0), so the absolute
    /// error of `mu_j` is ~ `eps / |eta_1|` and the relative error of
    /// `eta_j = 1/mu_j` ~ `eps |eta_j / eta_1|`, for every N.
    #[test]
    fn error_falls_geometrically_and_stays_at_the_floor_up_to_n_150() {
        for j in [1, 4] {
            let exact = C64::new(beam_eta(j), 0.0);
            let floor = 1e-13 * beam_eta(j) / beam_eta(1);
            let err = |n: usize| rel(raw_nearest(n, 0.0, exact), exact);
            // Geometric phase: every +2 in N gains a factor >= 4 until the floor.
            let mut previous = err(4);
            let mut n = 6;
            while previous > floor {
                let e = err(n);
                assert!(
                    e <= (previous / 4.0).max(floor),
                    "mode {j}, N = {n}: {e:e} after {previous:e}"
                );
                previous = e;
                n += 2;
            }
            assert!(n <= 30, "mode {j} reached the floor only at N = {n}");
            for n in (n..=150).step_by(3) {
                let e = err(n);
                assert!(
                    e < floor,
                    "mode {j}, N = {n}: error {e:e} above the floor bound {floor:e}"
                );
            }
        }
    }

    #[test]
    fn no_spurious_modes_at_n_150() {
        let c = Chebyshev::new(150).unwrap();
        let s = c.spectrum(0.0, 10).unwrap();
        for (j, z) in s.eigenvalues.iter().enumerate() {
            let exact = C64::new(beam_eta(j + 1), 0.0);
            assert_eq!(z.im, 0.0);
            assert!(rel(*z, exact) < 1e-10, "mode {}: {z} vs {exact}", j + 1);
        }
        assert!(rel(s.leading().unwrap(), C64::new(beam_eta(1), 0.0)) < 1e-13);
        // The raw spectrum too: no eigenvalue to the right of the first mode.
        let raw = Pencil::new(Problem::PAPER, 150).eigenvalues(0.0).unwrap();
        assert!(raw.iter().all(|z| z.re <= beam_eta(1) * (1.0 - 1e-12)));
    }

    #[test]
    fn conjugate_pairs_at_sigma_40() {
        let c = Chebyshev::new(DEFAULT_N).unwrap();
        let s = c.spectrum(40.0, 6).unwrap();
        let e = &s.eigenvalues;
        assert!(
            e[0].im > 0.0 && e[0].re > 0.0,
            "past the Hopf point the leading pair is unstable: {}",
            e[0]
        );
        assert_eq!(e[1], e[0].conj());
        let mut i = 0;
        while i < e.len() {
            if e[i].im != 0.0 {
                assert!(e[i].im > 0.0);
                if i + 1 < e.len() {
                    assert_eq!(e[i + 1], e[i].conj());
                }
                i += 2;
            } else {
                i += 1;
            }
        }
    }

    /// Centred quotient `q(h) = (eta(s+h) - eta(s-h)) / 2h`: truncation
    /// `~ h^2 |d3 eta / d sigma3| / 6`, estimated by `|q(h) - q(2h)| / 3`; roundoff
    /// `~ delta / h` with `delta ~ 1e-14 |eta|` (10x the measured ~1e-15).
    #[test]
    fn derivative_agrees_with_centred_difference_quotient() {
        let c = Chebyshev::new(DEFAULT_N).unwrap();
        for (sigma, guess) in [
            (5.0, C64::new(beam_eta(1), 0.0)),
            (37.7, C64::new(0.0, 191.0)),
            (100.0, C64::new(1000.0, 500.0)),
        ] {
            let t = c.eigenvalue_near(sigma, guess).unwrap();
            let at = |s: f64| c.eigenvalue_near(s, t.eta).unwrap().eta;
            let h = 1e-3;
            let q = |h: f64| (at(sigma + h) - at(sigma - h)) / (2.0 * h);
            let (q1, q2) = (q(h), q(2.0 * h));
            let bound = 2.0 * (q1 - q2).norm() / 3.0 + 1e-14 * t.eta.norm() / h;
            let err = (t.deta_dsigma - q1).norm();
            println!("sigma {sigma}: eta' {} err {err:.2e} bound {bound:.2e}", t.deta_dsigma);
            assert!(
                err <= bound,
                "sigma = {sigma}: eta' = {} vs q = {q1}, err {err:e}, bound {bound:e}",
                t.deta_dsigma
            );
        }
    }

    /// The Rayleigh-quotient shifts keep `eigenvalue_near` on the eigenvalue nearest
    /// the guess: on the four problems, from cold guesses (the bench's `1 + 190i`,
    /// points between modes) and from guesses 1e-2 .. 1e-9 off each of the six leading
    /// values, the result is the dense spectrum's (`Pencil::eigenvalues`, an
    /// independent eigensolver) nearest eigenvalue to 1e-9 relative, wherever that one
    /// is nearer than the runner-up by a factor 2 (otherwise "nearest" is the
    /// fallback's tie). 1e-9: the dense values of the higher modes are only good to
    /// `eps |eta_j / eta_1|` and more (1.1e-12 measured at `eta = -7.6e4`,
    /// clamped/distributed, sigma = 100), while a wrong eigenvalue is off by at least
    /// the relative gap, >= 1e-2 here.
    /// The member of `spectrum` nearest `g`, if the next is at least twice as far (a
    /// guess that inverse iteration must resolve).
    fn isolated_nearest(spectrum: &[C64], g: C64) -> Option<C64> {
        let mut by_distance = spectrum.to_vec();
        by_distance.sort_by(|a, b| (a - g).norm().total_cmp(&(b - g).norm()));
        let (first, second) = (by_distance[0], by_distance[1]);
        ((second - g).norm() >= 2.0 * (first - g).norm()).then_some(first)
    }

    #[test]
    fn eigenvalue_near_returns_the_dense_spectrums_nearest_eigenvalue() {
        for problem in Problem::ALL {
            let c = Chebyshev::for_problem(problem, DEFAULT_N).unwrap();
            for sigma in [0.0, 10.0, 37.7, 100.0, 174.6] {
                let dense = c.fine.eigenvalues(sigma).unwrap();
                let lead = c.spectrum(sigma, 6).unwrap().eigenvalues;
                let mut guesses = vec![C64::new(1.0, 190.0), C64::new(-300.0, 50.0), C64::new(-2000.0, 0.0)];
                for z in &lead {
                    for off in [1e-2, 1e-5, 1e-9] {
                        guesses.push(z + C64::new(off, 0.7 * off) * z.norm().max(1.0));
                    }
                }
                for g in guesses {
                    let Some(first) = isolated_nearest(&dense, g) else {
                        continue;
                    };
                    let eta = c.eigenvalue_near(sigma, g).unwrap().eta;
                    assert!(
                        (eta - first).norm() <= 1e-9 * first.norm().max(c.fine.shift(sigma)).max(1.0),
                        "{} sigma = {sigma}, guess {g}: {eta} vs nearest {first}",
                        problem.label()
                    );
                }
            }
        }
    }

    #[test]
    fn eigenvalue_near_breaks_a_conjugate_tie_upward() {
        // A real guess is equidistant from both members of the Hopf pair: the
        // fast path cannot converge, the fallback picks the im > 0 member.
        let c = Chebyshev::new(DEFAULT_N).unwrap();
        let t = c.eigenvalue_near(37.7, C64::new(0.0, 0.0)).unwrap();
        let lead = c.spectrum(37.7, 2).unwrap().leading().unwrap();
        assert!(t.eta.im > 0.0);
        assert!(rel(t.eta, lead) < 1e-13, "{} vs {lead}", t.eta);
    }

    /// From guesses 0.3% .. 3% off each of the six leading eigenvalues, in six
    /// directions, wherever the nearest eigenvalue is at least twice as near as the
    /// next: `eigenvalue_near` returns the nearest. With the seventh round's shift rule
    /// (move to the quotient once the backward error is below 1e-2) it did not in 135
    /// of these (e.g. pinned/tip, N = 24, sigma = 0: -10867.6 from 0.3% off -31780.1):
    /// a quotient after one or two sweeps can still be a mixture's (near the pinned
    /// rigid mode's 0), and the moved shift ended on another eigenvalue. Reference: the
    /// dense spectrum of the same pencil.
    #[test]
    fn eigenvalue_near_from_a_few_percent_off_returns_the_nearest() {
        let mut wrong = Vec::new();
        for problem in Problem::ALL {
            for n in [24, 32] {
                let c = Chebyshev::for_problem(problem, n).unwrap();
                for sigma in [0.0, 10.0, 20.0, 37.7, 100.0, 174.6] {
                    let dense = c.fine.eigenvalues(sigma).unwrap();
                    let lead = c.spectrum(sigma, 6).unwrap().eigenvalues;
                    for z in &lead {
                        for off in [3e-2, 1e-2, 3e-3] {
                            for angle in [0.0, 0.7, 1.5, 2.5, -1.0, 3.0] {
                                let g = z + C64::from_polar(off * z.norm().max(1.0), angle);
                                let Some(first) = isolated_nearest(&dense, g) else {
                                    continue;
                                };
                                let eta = c.eigenvalue_near(sigma, g).unwrap().eta;
                                if (eta - first).norm() > 1e-9 * first.norm().max(1.0) {
                                    wrong.push(format!(
                                        "{} N = {n} sigma = {sigma}, guess {g}: {eta} vs {first}",
                                        problem.label()
                                    ));
                                }
                            }
                        }
                    }
                }
            }
        }
        assert!(wrong.is_empty(), "{} not the nearest, e.g. {}", wrong.len(), wrong[0]);
    }

    #[test]
    fn leading_six_at_default_n_match_n_100_on_the_paper_range() {
        let c = Chebyshev::new(DEFAULT_N).unwrap();
        let r = Chebyshev::new(100).unwrap();
        for sigma in [0.0, 10.0, 20.0509536, 30.0, 37.7, 60.0, 100.0, 141.0, 174.6, 200.0] {
            let a = c.spectrum(sigma, 6).unwrap().eigenvalues;
            let b = r.spectrum(sigma, 6).unwrap().eigenvalues;
            for (x, y) in a.iter().zip(&b) {
                assert!(rel(*x, *y) <= AGREEMENT_TOL, "sigma = {sigma}: {x} vs {y}");
            }
        }
    }

    #[test]
    fn bad_inputs_are_errors_not_panics() {
        for n in [0, MIN_N - 1, MAX_N + 1] {
            assert!(
                matches!(Chebyshev::new(n), Err(Error::InvalidResolution { .. })),
                "n = {n}"
            );
        }
        let c = Chebyshev::new(DEFAULT_N).unwrap();
        assert!(c.with_resolution(3).is_err());
        assert!(matches!(c.spectrum(1.0, 0), Err(Error::InvalidParameter { .. })));
        assert!(matches!(c.spectrum(1.0, 1000), Err(Error::TooManyEigenvalues { .. })));
        for sigma in [f64::NAN, f64::INFINITY, -1.0, 2.0 * crate::problem::SIGMA_MAX] {
            assert!(matches!(c.spectrum(sigma, 1), Err(Error::InvalidParameter { .. })));
            assert!(matches!(
                c.eigenvalue_near(sigma, C64::new(0.0, 1.0)),
                Err(Error::InvalidParameter { .. })
            ));
        }
        assert!(matches!(
            c.eigenvalue_near(1.0, C64::new(f64::NAN, 0.0)),
            Err(Error::InvalidParameter { .. })
        ));
        // Far beyond the resolution: an honest refusal, not unverified values.
        let small = Chebyshev::new(MIN_N).unwrap();
        assert!(matches!(
            small.spectrum(crate::problem::SIGMA_MAX, 1),
            Err(Error::TooManyEigenvalues { .. })
        ));
    }

    /// The pinned pencil's structure, exactly: `A e_p = 0` (the slope column: `L s = 0`),
    /// `B e_p = s`, the row `s = 0` of `B` zero; and the basis `Q` (columns `!= p` of
    /// `H`) orthonormal and orthogonal to the constraint row `r`, to rounding
    /// (`~ eps sqrt(N)`; bound 100 eps).
    #[test]
    fn pinned_basis_is_orthonormal_and_the_slope_column_is_the_rigid_mode() {
        for load in [Load::Tip, Load::Distributed] {
            for n in [MIN_N, DEFAULT_N, 100] {
                let p = Pencil::new(Problem::new(Base::Pinned, load), n);
                let clamped = Pencil::new(Problem::new(Base::Clamped, Load::Tip), n);
                let r: Vec<f64> = (0..=n).map(|col| clamped.j2[(n, col)]).collect();
                let basis = pinned_basis(&r, n);
                let col = basis.p;
                let a = p.a(37.7);
                for i in 0..=n {
                    assert_eq!(a[(i, col)], 0.0);
                    assert_eq!(p.j0[(i, col)], node_s(i, n));
                    assert_eq!(p.j0[(n, i)], 0.0);
                }
                // H = -A0 outside column p (A0 = -[H, 0]); H^T H = I, r^T H e_j = 0 for j != p.
                let a0 = p.a0.as_ref().unwrap();
                let rnorm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
                for j in (0..=n).filter(|&j| j != col) {
                    let dot_r: f64 = (0..=n).map(|i| -a0[(i, j)] * r[i]).sum();
                    assert!(
                        dot_r.abs() <= 100.0 * f64::EPSILON * rnorm,
                        "N = {n}, column {j}: {dot_r:e}"
                    );
                    for k in (0..=n).filter(|&k| k != col) {
                        let g: f64 = (0..=n).map(|i| a0[(i, j)] * a0[(i, k)]).sum();
                        let want = if j == k { 1.0 } else { 0.0 };
                        assert!((g - want).abs() <= 100.0 * f64::EPSILON, "N = {n}, ({j}, {k}): {g}");
                    }
                }
            }
        }
    }

    /// Development measurement (not a test): the tables of the module documentation.
    /// `cargo test --release --lib chebyshev::tests::measure_problems -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn measure_problems() {
        let lead = |p: Problem, n: usize, sigma: f64| -> Vec<C64> {
            let bound = max_real_part(sigma);
            let v: Vec<C64> = Pencil::new(p, n)
                .eigenvalues(sigma)
                .unwrap()
                .into_iter()
                .filter(|z| z.re <= bound + 1e-8 * bound.max(1.0))
                .collect();
            sort_leading(v)
        };
        for p in Problem::ALL {
            for sigma in [0.0, 20.0, 37.7, 100.0] {
                let r = lead(p, 300, sigma);
                let mut line = format!("{} sigma {sigma}:", p.label());
                for n in [12, 16, 20, 24, 32, 50, 100, 150, 200] {
                    let e = lead(p, n, sigma);
                    let worst = (0..6)
                        .map(|j| (e[j] - r[j]).norm() / r[j].norm().max(1.0))
                        .fold(0.0, f64::max);
                    line += &format!(" {n}:{worst:.0e}");
                }
                println!("{line}");
            }
            let c = Chebyshev::for_problem(p, DEFAULT_N).unwrap();
            let (mut fewest, mut at) = (usize::MAX, 0.0);
            for k in 0..=400 {
                let sigma = 0.5 * k as f64;
                let t = c.trusted(sigma, usize::MAX).unwrap().len();
                if t < fewest {
                    fewest = t;
                    at = sigma;
                }
            }
            println!(
                "{}: N = 24 trusts at least {fewest} on [0, 200] (fewest at sigma = {at})",
                p.label()
            );
            let mut times: Vec<f64> = (0..51)
                .map(|_| {
                    let start = std::time::Instant::now();
                    std::hint::black_box(c.spectrum(37.7, 6).unwrap());
                    start.elapsed().as_secs_f64()
                })
                .collect();
            times.sort_by(f64::total_cmp);
            println!("{}: spectrum(37.7, 6) at N = 24, median {:.2e} s", p.label(), times[25]);
        }
    }

    /// Minimum seconds of `f` over `runs` calls (the machine is shared: the minimum
    /// is the stable statistic for comparing two codes; criterion gives medians).
    fn fastest(runs: usize, mut f: impl FnMut()) -> f64 {
        let mut times: Vec<f64> = (0..runs)
            .map(|_| {
                let start = std::time::Instant::now();
                f();
                start.elapsed().as_secs_f64()
            })
            .collect();
        times.sort_by(f64::total_cmp);
        times[0]
    }

    /// Development measurement (not a test): the costs behind the choices of this module.
    /// `cargo test --release --lib chebyshev::tests::time_parts -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn time_parts() {
        faer::set_global_parallelism(faer::Par::Seq);
        for m in [17, 25, 33] {
            let k: Vec<C64> = (0..m * m)
                .map(|i| C64::new(((i * 7919) % 101) as f64 - 50.0, ((i * 31) % 17) as f64))
                .collect();
            let mut x = vec![C64::new(1.0, 0.0); m];
            // `lu::Lu` itself hands orders above `lu::SMALL` to faer.
            let hand = fastest(2001, || {
                let f = lu::Lu::new(m, k.clone());
                f.solve(&mut x);
                f.solve_adjoint(&mut x);
            });
            let mat = Mat::<C64>::from_fn(m, m, |i, j| k[i * m + j]);
            let faer = fastest(2001, || {
                let f = mat.partial_piv_lu();
                let mut b = Mat::<C64>::from_fn(m, 1, |i, _| x[i]);
                f.solve_in_place(&mut b);
                f.solve_adjoint_in_place(&mut b);
                std::hint::black_box(&b);
            });
            println!("m = {m}: lu::Lu + solves {hand:.2e}, faer LU + solves {faer:.2e}");
        }
        for n in [14, 16, 20, 24, 40, 64, 80] {
            let p = Pencil::new(Problem::PAPER, n);
            let eig = fastest(501, || {
                std::hint::black_box(p.eigenvalues(37.7).unwrap());
            });
            let m = p.a(37.7).partial_piv_lu().solve(&p.j0);
            let only = fastest(501, || {
                std::hint::black_box(m.eigenvalues().unwrap());
            });
            let c = Chebyshev::new(n).unwrap();
            let spec = fastest(501, || {
                std::hint::black_box(c.spectrum(37.7, 2).unwrap());
            });
            let near = fastest(501, || {
                std::hint::black_box(c.eigenvalue_near(37.7, C64::new(1.0, 190.0)).unwrap());
            });
            let sweeps = |g: C64| match p.inverse_iteration(37.7, g, MAX_SWEEPS, Sides::Both, 2) {
                Ok(Ok(t)) => t.sweeps,
                _ => 0,
            };
            let lead = c.spectrum(37.7, 2).unwrap().eigenvalues[0];
            let warm = lead + C64::new(1e-6, 1e-6) * lead.norm();
            println!(
                "N = {n}: sweeps from 1 + 190i: {}, from eta (1 + 1e-6): {}, companion check: {:?}",
                sweeps(C64::new(1.0, 190.0)),
                sweeps(warm),
                c.coarse()
                    .inverse_iteration(37.7, lead, COMPANION_SWEEPS, Sides::Right, 1)
                    .map(|r| r.map(|t| t.sweeps))
            );
            for sigma in [5.0, 37.7, 150.0] {
                for count in [2, 4, 6, 8, 10] {
                    let fast = fastest(301, || {
                        std::hint::black_box(c.trusted_by(sigma, count, false).unwrap());
                    });
                    let dense = fastest(301, || {
                        std::hint::black_box(c.trusted_by(sigma, count, true).unwrap());
                    });
                    assert_eq!(
                        c.trusted_by(sigma, count, false).unwrap(),
                        c.trusted_by(sigma, count, true).unwrap()
                    );
                    println!("N = {n}, sigma {sigma}, count {count}: companion checks {fast:.2e}, dense companion {dense:.2e}");
                }
            }
            println!("N = {n}: Pencil::eigenvalues {eig:.2e}, faer eigenvalues of M {only:.2e}, spectrum(count 2) {spec:.2e}, near {near:.2e}");
        }
    }

    /// Development measurement (not a test): `Pencil::eigenvalues` by the module's own
    /// LU and QR against faer's, by order (where `hqr::SMALL` should lie).
    /// `cargo test --release --lib chebyshev::tests::measure_dense_orders -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn measure_dense_orders() {
        faer::set_global_parallelism(faer::Par::Seq);
        for n in [16, 20, 24, 30, 36, 40, 48, 64] {
            let p = Pencil::new(Problem::PAPER, n);
            let own = fastest(301, || {
                std::hint::black_box(p.eigenvalues_by(37.7, true).unwrap());
            });
            let faer = fastest(301, || {
                std::hint::black_box(p.eigenvalues_by(37.7, false).unwrap());
            });
            let (a, b) = (
                sort_leading(p.eigenvalues_by(37.7, true).unwrap()),
                sort_leading(p.eigenvalues_by(37.7, false).unwrap()),
            );
            let worst = a
                .iter()
                .zip(&b)
                .take(8)
                .map(|(x, y)| (x - y).norm() / y.norm())
                .fold(0.0, f64::max);
            println!(
                "N = {n}: own {own:.2e} s, faer {faer:.2e} s, ratio {:.2}, leading 8 differ by {worst:.1e}",
                own / faer
            );
        }
        // The Rayleigh iteration's backward error sweep by sweep from the bench's guess.
        for n in [16, 24] {
            let p = Pencil::new(Problem::PAPER, n);
            let trace: Vec<String> = (1..=5)
                .map(
                    |k| match p.rayleigh_iteration(37.7, C64::new(1.0, 190.0), k, RAYLEIGH).unwrap() {
                        Ok(t) => format!("done ({} sweeps, {} LUs)", t.sweeps, t.factorisations),
                        Err(r) => format!("{r:.1e}"),
                    },
                )
                .collect();
            println!(
                "N = {n}: residuals after 1..5 sweeps from 1 + 190i: {}",
                trace.join(", ")
            );
        }
    }

    /// Development measurement (not a test): sweeps and LUs of the Rayleigh iteration
    /// under several shift policies, and the largest error of `eta` and `eta'` against
    /// shooting (exact) over guesses at several distances, four problems, N = 16 and 24.
    /// `cargo test --release --lib chebyshev::tests::measure_policies -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn measure_policies() {
        use crate::methods::shooting::Shooting;
        faer::set_global_parallelism(faer::Par::Seq);
        let policies = [
            ("current 1e-2/1e-6 after a decrease", RAYLEIGH),
            (
                "1e-2/1e-6 (the seventh round's)",
                iteration::ShiftPolicy {
                    after_decrease: false,
                    ..RAYLEIGH
                },
            ),
            (
                "1e-4/1e-8",
                iteration::ShiftPolicy {
                    switch_below: 1e-4,
                    refactor_above: 1e-8,
                    after_decrease: false,
                },
            ),
            (
                "1e-4/1e-9",
                iteration::ShiftPolicy {
                    switch_below: 1e-4,
                    refactor_above: 1e-9,
                    after_decrease: false,
                },
            ),
            (
                "3e-4/1e-8",
                iteration::ShiftPolicy {
                    switch_below: 3e-4,
                    refactor_above: 1e-8,
                    after_decrease: false,
                },
            ),
            (
                "1e-5/1e-9",
                iteration::ShiftPolicy {
                    switch_below: 1e-5,
                    refactor_above: 1e-9,
                    after_decrease: false,
                },
            ),
            (
                "1e-2/1e-9",
                iteration::ShiftPolicy {
                    switch_below: 1e-2,
                    refactor_above: 1e-9,
                    after_decrease: false,
                },
            ),
        ];
        for problem in Problem::ALL {
            let shoot = Shooting::for_problem(problem).unwrap();
            for n in [16, 24] {
                let p = Pencil::new(problem, n);
                let c = Chebyshev::for_problem(problem, n).unwrap();
                let mut totals = vec![(0usize, 0usize, 0.0f64, 0.0f64, 0usize); policies.len()];
                for sigma in [0.0, 5.0, 20.0, 37.7, 60.0, 120.0, 174.6] {
                    let lead = c.spectrum(sigma, 2).unwrap().eigenvalues;
                    let mut guesses = vec![C64::new(1.0, 190.0), C64::new(-5.0, 0.0), C64::new(-100.0, 30.0)];
                    for z in &lead {
                        for d in [3e-2, 1e-2, 1e-3, 1e-5, 1e-7, 1e-9] {
                            guesses.push(z * C64::new(1.0 + d, d));
                        }
                    }
                    for g in guesses {
                        for (k, (_, policy)) in policies.iter().enumerate() {
                            let Ok(Ok(t)) = p.rayleigh_iteration(sigma, g, MAX_SWEEPS, *policy) else {
                                totals[k].4 += 1;
                                continue;
                            };
                            let (wbv, wav, wj2v) = p.quotient_dots(sigma, &t.v, &t.w);
                            let (eta, deta) = (wav / wbv, -wj2v / wbv);
                            let exact = shoot.eigenvalue_near(sigma, eta).unwrap();
                            totals[k].0 += t.sweeps;
                            totals[k].1 += t.factorisations;
                            totals[k].2 = totals[k].2.max((eta - exact.eta).norm() / exact.eta.norm().max(1.0));
                            totals[k].3 = totals[k]
                                .3
                                .max((deta - exact.deta_dsigma).norm() / exact.deta_dsigma.norm().max(1.0));
                        }
                    }
                    if n == 16 && sigma == 37.7 {
                        for (label, policy) in &policies {
                            let trace: Vec<String> = (1..=5)
                                .map(
                                    |k| match p.rayleigh_iteration(37.7, C64::new(1.0, 190.0), k, *policy).unwrap() {
                                        Ok(t) => format!("done ({} sweeps, {} LUs)", t.sweeps, t.factorisations),
                                        Err(r) => format!("{r:.1e}"),
                                    },
                                )
                                .collect();
                            println!("  {label}: from 1 + 190i: {}", trace.join(", "));
                        }
                    }
                }
                for ((label, _), (sweeps, lus, e, de, failed)) in policies.iter().zip(&totals) {
                    println!(
                        "{} N = {n} {label}: sweeps {sweeps}, LUs {lus}, worst |eta| err {e:.1e}, worst |eta'| err {de:.1e}, not converged {failed}",
                        problem.label()
                    );
                }
            }
        }
    }

    /// Development measurement (not a test): sweeps, factorisations and time of
    /// `eigenvalue_near`'s iteration, fixed shift against Rayleigh-quotient shifts,
    /// and the Hopf polish.
    /// `cargo test --release --lib chebyshev::tests::measure_rayleigh -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn measure_rayleigh() {
        faer::set_global_parallelism(faer::Par::Seq);
        for problem in Problem::ALL {
            for n in [16, 24, 40] {
                let p = Pencil::new(problem, n);
                let c = Chebyshev::for_problem(problem, n).unwrap();
                let lead = c.spectrum(37.7, 2).unwrap().eigenvalues[0];
                for (label, g) in [
                    ("1 + 190i", C64::new(1.0, 190.0)),
                    ("1e-2", lead * C64::new(1.0 + 1e-2, 1e-2)),
                    ("1e-5", lead * C64::new(1.0 + 1e-5, 1e-5)),
                    ("1e-9", lead * C64::new(1.0 + 1e-9, 1e-9)),
                ] {
                    let old = p.inverse_iteration(37.7, g, MAX_SWEEPS, Sides::Both, 2).unwrap().ok();
                    let new = p.rayleigh_iteration(37.7, g, MAX_SWEEPS, RAYLEIGH).unwrap().ok();
                    let fixed = iteration::ShiftPolicy {
                        switch_below: 0.0,
                        refactor_above: 0.0,
                        after_decrease: false,
                    };
                    let once = p.rayleigh_iteration(37.7, g, MAX_SWEEPS, fixed).unwrap().ok();
                    let t_once = fastest(301, || {
                        let _ = std::hint::black_box(p.rayleigh_iteration(37.7, g, MAX_SWEEPS, fixed).unwrap());
                    });
                    println!(
                        "  fixed shift, stop at once: {:?} sweeps {t_once:.2e} s",
                        once.as_ref().map(|t| t.sweeps)
                    );
                    let t_old = fastest(301, || {
                        let _ = std::hint::black_box(p.inverse_iteration(37.7, g, MAX_SWEEPS, Sides::Both, 2).unwrap());
                    });
                    let t_new = fastest(301, || {
                        let _ = std::hint::black_box(p.rayleigh_iteration(37.7, g, MAX_SWEEPS, RAYLEIGH).unwrap());
                    });
                    let near = fastest(301, || {
                        std::hint::black_box(c.eigenvalue_near(37.7, g).unwrap());
                    });
                    println!(
                        "{} N = {n}, guess {label}: fixed {:?} sweeps {t_old:.2e} s; rayleigh {:?} sweeps/LUs {t_new:.2e} s, \
                         |eta diff| {:.1e}; eigenvalue_near {near:.2e} s",
                        problem.label(),
                        old.as_ref().map(|t| t.sweeps),
                        new.as_ref().map(|t| (t.sweeps, t.factorisations)),
                        match (&old, &new) {
                            (Some(a), Some(b)) => (a.eta - b.eta).norm() / a.eta.norm(),
                            _ => f64::NAN,
                        }
                    );
                }
                if problem == Problem::PAPER {
                    let polish = fastest(201, || {
                        std::hint::black_box(crate::critical::polish_hopf(&c, 37.7, 191.0).unwrap());
                    });
                    let m = n + 1;
                    let k = p.shifted(37.7, lead);
                    let lu_time = fastest(1001, || {
                        std::hint::black_box(lu::Lu::new(m, k.clone()));
                    });
                    let build = fastest(1001, || {
                        std::hint::black_box(p.shifted(37.7, lead));
                    });
                    let f = lu::Lu::new(m, k.clone());
                    let mut x = vec![C64::new(1.0, 0.5); m];
                    let solves = fastest(1001, || {
                        f.solve(&mut x);
                        f.solve_adjoint(&mut x);
                    });
                    let mut y = x.clone();
                    let products = fastest(1001, || {
                        p.b_times(&x, &mut y, false);
                        p.b_times(&y, &mut x, true);
                    });
                    println!(
                        "N = {n}: polish_hopf {polish:.2e} s; K build {build:.2e}, LU {lu_time:.2e}, \
                         solve + adjoint {solves:.2e}, B + B^T products {products:.2e} s"
                    );
                }
            }
        }
    }

    /// The trust test's guarantee, as the documentation of [`Chebyshev::trusted`]
    /// states it: on `0 <= sigma <= 200` every trusted list at N = 16 .. 100 is the
    /// leading part of the N = 200 one, each value within `AGREEMENT_TOL` (relative,
    /// as the test measures it) of N = 200's; and the companion confirmations take
    /// the same decisions as the full companion spectrum (the list for `count` 4
    /// equals the full test's first 4). Step 10 here (21 points; the documented
    /// check uses step 0.5, `measure_trust`).
    #[test]
    fn trusted_lists_are_leading_parts_of_n_200_and_confirmations_match_the_full_test() {
        check_trust(10.0, false);
    }

    /// `cargo test --release --lib chebyshev::tests::measure_trust -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn measure_trust() {
        check_trust(0.5, true);
    }

    fn check_trust(step: f64, print: bool) {
        for problem in Problem::ALL {
            let reference = Chebyshev::for_problem(problem, 200).unwrap();
            let methods: Vec<Chebyshev> = [16, 20, 24, 40, 100]
                .iter()
                .map(|&n| Chebyshev::for_problem(problem, n).unwrap())
                .collect();
            let mut worst = vec![0.0f64; methods.len()];
            let points = (200.0 / step) as usize;
            for k in 0..=points {
                let sigma = step * k as f64;
                let truth = reference.trusted(sigma, usize::MAX).unwrap();
                let floor = reference.fine.shift(sigma).max(1.0);
                for (c, worst) in methods.iter().zip(&mut worst) {
                    let full = c.trusted_by(sigma, usize::MAX, true).unwrap();
                    for limit in 1..=FAST_CHECKS {
                        let fast = c.trusted_by(sigma, limit, false).unwrap();
                        let want = &full[..limit.min(full.len())];
                        assert_eq!(
                            fast,
                            want,
                            "{} N = {} sigma = {sigma} count {limit}",
                            problem.label(),
                            c.n
                        );
                    }
                    assert!(
                        full.len() <= truth.len(),
                        "{} N = {} sigma = {sigma}",
                        problem.label(),
                        c.n
                    );
                    for (z, t) in full.iter().zip(&truth) {
                        let d = (z - t).norm() / t.norm().max(floor);
                        *worst = worst.max(d);
                        assert!(
                            d <= AGREEMENT_TOL,
                            "{} N = {} sigma = {sigma}: {z} vs {t}",
                            problem.label(),
                            c.n
                        );
                    }
                }
            }
            if print {
                let line: Vec<String> = methods
                    .iter()
                    .zip(&worst)
                    .map(|(c, w)| format!("N = {}: {w:.0e}", c.n))
                    .collect();
                println!(
                    "{}: worst relative difference from N = 200: {}",
                    problem.label(),
                    line.join(", ")
                );
            }
        }
    }
}
