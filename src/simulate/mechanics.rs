//! The spatially discrete filament: energy, node forces, drag, and the residual of one
//! implicit step with its analytic (banded) Jacobian.
//!
//! Nodes `X_0 .. X_N` (`N = ns`), `ds = 1/N`; `X_0`, `X_1` are fixed by the clamp and
//! the free nodes `X_2 .. X_N` carry the unknowns, two per node (`x`, `y`), node `i`
//! at indices `2(i-2)`, `2(i-2)+1`.
//!
//! # Energy
//! `E = (ds/2) sum_{j=1}^{N-1} kappa_j^2 + (k_s ds/2) sum_{j=0}^{N-1} e_{j+1/2}^2`, with
//! - the SI's simplified discrete curvature (eq. disc_curv) with the *unnormalised*
//!   segment tangents `t_{j+1/2} = (X_{j+1}-X_j)/ds` and `n = rot(pi/2) t`:
//!   `kappa_j = (n_{j-1/2}.t_{j+1/2} - n_{j+1/2}.t_{j-1/2})/(2 ds) = (t_{j-1/2} x t_{j+1/2})/ds`,
//!   i.e. `kappa_j = c_j/ds^3` with `c_j = (X_j - X_{j-1}) x (X_{j+1} - X_j)` (2-D cross
//!   product), at the interior nodes `j = 1 .. N-1` only (as the SI says); the tip has no
//!   curvature, which is the discrete torque-free condition `X_ss(1) = 0`;
//! - the stretching penalty with strain `e_{j+1/2} = |X_{j+1}-X_j|/ds - 1`, so that the
//!   tension is `T_{j+1/2} = dE/d(ds e)/ds = k_s e` as the SI defines it. The SI writes the
//!   energy as `(1/2) int T^2 ds`, which with `T = k_s e` would be `(k_s^2/2) int e^2` and
//!   a tension `k_s^2 e`: inconsistent with its own `T`; we use `(k_s/2) int e^2 ds`.
//!
//! # Forces as densities
//! The node force is `-dE/dX_i` plus the follower force at the tip,
//! `P_N = -sigma (X_N - X_{N-1})/ds` (the SI's expression: an unnormalised tangent, so
//! its magnitude follows the compressed segment). Every node force is turned into a
//! density by the node's control length `w_i`: `ds` at interior nodes, and at the tip
//! `ds/2` or `ds` ([`TipControl`]). Gradient *and* point force are divided by the same
//! `w_N`: the tip equation `w_N (drag) = -dE/dX_N + P_N` then says, as `ds -> 0`,
//! that the internal force balances the applied one, i.e. eq. bc3; a different divisor
//! for the point force would give `X_sss(1) = ... 2 sigma ...`, a wrong boundary condition.
//! Of the two consistent choices, `w_N = ds` gives second-order convergence of the
//! linear eigenvalue and `w_N = ds/2` only first order (measured; see the parent
//! module), so `ds` is the default. (The last node has no curvature of its own, so the
//! energy gradient at `X_N` already spans a whole segment's worth of elastic forces.)
//!
//! # A distributed follower load (`--load distributed`)
//! SkellySim's density `f = -sigma x_s` (`sigma = f L^3/B` in total, pushing toward the
//! base) replaces the tip force. At every free node it is a *density*, taken along the
//! same unnormalised node tangent as the drag below: `f_i = -sigma (X_hi - X_lo)/((hi -
//! lo) ds)`, the centred difference `(X_{i+1} - X_{i-1})/(2 ds)` at interior nodes and the
//! last segment `(X_N - X_{N-1})/ds` at the tip. It is added to the force density after
//! the energy gradient is divided by `w_i`, so the node's applied force is `w_i f_i`, the
//! density times the same control length the drag is weighted by. As `ds -> 0` the
//! tip's share `w_N f_N = O(ds)` vanishes: no point force at the free end, i.e. the
//! continuum's `T(1) = 0` and `X_sss(1) = 0`. Its Jacobian is constant: `d f_i/d X_hi =
//! -sigma/((hi - lo) ds) I`, `d f_i/d X_lo = +sigma/((hi - lo) ds) I`.
//!
//! The continuum limit, from the force balance (drag = `-B X_ssss + (T X_s)_s + f`,
//! `|X_s| = 1`): the axial balance of the straight state, `T_s - sigma = 0`, `T(1) = 0`,
//! gives `T(s) = -sigma (1 - s)`; linearised in `y`, the transverse balance is
//! `y_t = -y_ssss + (T y_s)_s - sigma y_s = -y_ssss - sigma (1 - s) y_ss + sigma y_s - sigma y_s`:
//! the `y_s` of the tension's gradient and the normal component of `f` cancel, leaving
//! `L = -d^4/ds^4 - sigma (1 - s) d^2/ds^2` ([`crate::problem::Load::Distributed`]).
//! The penalty carries the tension as a strain that now varies along the filament
//! (`T_{j+1/2} = k_s e_{j+1/2}`; the initial state solves the discrete axial balance for
//! it, see `Simulation::new`).
//!
//! # Drag
//! `C_i = R t_i t_i + n_i n_i = I + (R-1) t_i t_i` with the node tangent
//! `t_i = unit(X_{i+1} - X_{i-1})` (the direction of the average of the two adjacent
//! segment tangents) at `i < N` and `t_N = unit(X_N - X_{N-1})` (the last segment) at the
//! tip. `C` is evaluated at the *new* time level (fully implicit), so the scheme order is
//! not degraded by a lagged drag, and its derivative enters the Jacobian.

// 2x2 block algebra reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

use super::TipControl;
use crate::problem::Load;

/// A 2x2 block, row-major.
pub(crate) type Block = [[f64; 2]; 2];

/// Parameters of the discrete model (no time stepping).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Model {
    pub ns: usize,
    pub ds: f64,
    pub ks: f64,
    pub r: f64,
    pub sigma: f64,
    pub tip: TipControl,
    /// Where the follower force acts (the base is the SI's clamp).
    pub load: Load,
}

/// The coefficients of one implicit step, `X_t ~ (alpha0 X + hist)/dt` and
/// `residual = gamma C(X) X_t - f(X) - q` at every free node.
pub(crate) struct StepData<'a> {
    pub alpha0: f64,
    pub dt: f64,
    /// `alpha1 X^n + alpha2 X^{n-1}`, all nodes.
    pub hist: &'a [[f64; 2]],
    /// Effective drag coefficient after eliminating the polymer force.
    pub gamma: f64,
    /// Force density from the polymer history, all nodes (fixed ones ignored).
    pub q: &'a [[f64; 2]],
}

/// The banded Jacobian: for free node `i` (index `i-2`) the blocks `d G_i / d X_k` for
/// `k = i-2 ..= i+2` (offset `k - i + 2`); blocks that fall on fixed or missing nodes stay 0.
pub(crate) struct Banded {
    pub blocks: Vec<[Block; 5]>,
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// At interior node `j`, with the segments `a = X_j - X_{j-1}`, `b = X_{j+1} - X_j`:
/// their cross product `c` (the curvature is `c/ds^3`) and its gradients
/// `dc/da = (b_y, -b_x)`, `dc/db = (-a_y, a_x)`.
fn bend_terms(x: &[[f64; 2]], j: usize) -> (f64, [f64; 2], [f64; 2]) {
    let a = sub(x[j], x[j - 1]);
    let b = sub(x[j + 1], x[j]);
    (cross(a, b), [b[1], -b[0]], [-a[1], a[0]])
}

impl Model {
    /// Control length of node `i` (`2 <= i <= N`).
    pub fn weight(&self, i: usize) -> f64 {
        if i == self.ns {
            match self.tip {
                TipControl::HalfSegment => 0.5 * self.ds,
                TipControl::FullSegment => self.ds,
            }
        } else {
            self.ds
        }
    }

    /// Node forces `-dE/dX_i + P_i` (not densities), all nodes.
    pub fn node_forces(&self, x: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let n = self.ns;
        let mut f = vec![[0.0; 2]; n + 1];
        let ds5 = self.ds.powi(5);
        for j in 1..n {
            let (c, ga, gb) = bend_terms(x, j);
            let k = c / ds5;
            for d in 0..2 {
                f[j - 1][d] += k * ga[d];
                f[j][d] -= k * (ga[d] - gb[d]);
                f[j + 1][d] -= k * gb[d];
            }
        }
        for j in 0..n {
            let u = sub(x[j + 1], x[j]);
            let l = u[0].hypot(u[1]);
            let e = l / self.ds - 1.0;
            let p = self.ks * e / l;
            for d in 0..2 {
                f[j + 1][d] -= p * u[d];
                f[j][d] += p * u[d];
            }
        }
        if self.load == Load::Tip {
            let t = sub(x[n], x[n - 1]);
            for d in 0..2 {
                f[n][d] -= self.sigma * t[d] / self.ds;
            }
        }
        f
    }

    /// The distributed follower density's coefficient at node `i`: `f_i = -c (X_hi - X_lo)`
    /// with `c = sigma/((hi - lo) ds)` (see the module doc), and the two nodes.
    fn follower_density(&self, i: usize) -> (f64, usize, usize) {
        let (hi, lo) = self.tangent_nodes(i);
        (self.sigma / ((hi - lo) as f64 * self.ds), hi, lo)
    }

    /// Force densities `f_i = (-dE/dX_i + P_i)/w_i` at the free nodes (fixed ones 0).
    pub fn force_density(&self, x: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let mut f = self.node_forces(x);
        f[0] = [0.0; 2];
        f[1] = [0.0; 2];
        for (i, fi) in f.iter_mut().enumerate().skip(2) {
            let w = self.weight(i);
            fi[0] /= w;
            fi[1] /= w;
        }
        if self.load == Load::Distributed {
            for i in 2..=self.ns {
                let (c, hi, lo) = self.follower_density(i);
                for d in 0..2 {
                    f[i][d] -= c * (x[hi][d] - x[lo][d]);
                }
            }
        }
        f
    }

    /// The vector `u_i` whose direction is the node tangent of node `i >= 1`, and the
    /// two nodes it is the difference of (`u = X_hi - X_lo`).
    fn tangent_nodes(&self, i: usize) -> (usize, usize) {
        if i == self.ns {
            (i, i - 1)
        } else {
            (i + 1, i - 1)
        }
    }

    /// `C_i v` at node `i`.
    pub fn drag(&self, x: &[[f64; 2]], i: usize, v: [f64; 2]) -> [f64; 2] {
        let (hi, lo) = self.tangent_nodes(i);
        let u = sub(x[hi], x[lo]);
        let l = u[0].hypot(u[1]);
        let t = [u[0] / l, u[1] / l];
        let tv = t[0] * v[0] + t[1] * v[1];
        [v[0] + (self.r - 1.0) * t[0] * tv, v[1] + (self.r - 1.0) * t[1] * tv]
    }

    /// `C_i^{-1} v = v + (1/R - 1) t (t . v)` at node `i` (for explicit stepping).
    pub fn drag_inverse(&self, x: &[[f64; 2]], i: usize, v: [f64; 2]) -> [f64; 2] {
        let (hi, lo) = self.tangent_nodes(i);
        let u = sub(x[hi], x[lo]);
        let l = u[0].hypot(u[1]);
        let t = [u[0] / l, u[1] / l];
        let tv = t[0] * v[0] + t[1] * v[1];
        let k = 1.0 / self.r - 1.0;
        [v[0] + k * t[0] * tv, v[1] + k * t[1] * tv]
    }

    /// `C_i` as a matrix.
    fn drag_matrix(&self, x: &[[f64; 2]], i: usize) -> Block {
        let c0 = self.drag(x, i, [1.0, 0.0]);
        let c1 = self.drag(x, i, [0.0, 1.0]);
        [[c0[0], c1[0]], [c0[1], c1[1]]]
    }

    /// `d (C_i v) / d u` at fixed `v` (see the module doc).
    fn drag_derivative(&self, x: &[[f64; 2]], i: usize, v: [f64; 2]) -> Block {
        let (hi, lo) = self.tangent_nodes(i);
        let u = sub(x[hi], x[lo]);
        let l = u[0].hypot(u[1]);
        let t = [u[0] / l, u[1] / l];
        let tv = t[0] * v[0] + t[1] * v[1];
        let p = [[1.0 - t[0] * t[0], -t[0] * t[1]], [-t[1] * t[0], 1.0 - t[1] * t[1]]];
        let pv = [p[0][0] * v[0] + p[0][1] * v[1], p[1][0] * v[0] + p[1][1] * v[1]];
        let s = (self.r - 1.0) / l;
        let mut m = [[0.0; 2]; 2];
        for a in 0..2 {
            for b in 0..2 {
                m[a][b] = s * (t[a] * pv[b] + tv * p[a][b]);
            }
        }
        m
    }

    /// Velocities `(alpha0 X + hist)/dt` at all nodes (fixed ones meaningless).
    pub fn velocity(&self, x: &[[f64; 2]], sd: &StepData) -> Vec<[f64; 2]> {
        x.iter()
            .zip(sd.hist)
            .map(|(xi, h)| [(sd.alpha0 * xi[0] + h[0]) / sd.dt, (sd.alpha0 * xi[1] + h[1]) / sd.dt])
            .collect()
    }

    /// The residual `G_i = gamma C_i V_i - f_i - q_i` at the free nodes, flattened, and
    /// the force scale `max(1, sigma, |f|_inf, |gamma C V|_inf)` its tolerance is relative to.
    pub fn residual(&self, x: &[[f64; 2]], sd: &StepData) -> (Vec<f64>, f64) {
        let f = self.force_density(x);
        let v = self.velocity(x, sd);
        let mut g = Vec::with_capacity(2 * (self.ns - 1));
        let mut scale = 1.0f64.max(self.sigma);
        for i in 2..=self.ns {
            let cv = self.drag(x, i, v[i]);
            for d in 0..2 {
                let drag = sd.gamma * cv[d];
                scale = scale.max(drag.abs()).max(f[i][d].abs());
                g.push(drag - f[i][d] - sd.q[i][d]);
            }
        }
        (g, scale)
    }

    /// The analytic Jacobian `dG/dX` of [`Model::residual`], banded by blocks.
    pub fn jacobian(&self, x: &[[f64; 2]], sd: &StepData) -> Banded {
        let n = self.ns;
        // Stiffness blocks d(node force)/dX as a full (N+1) x 5 band over all nodes:
        // kf[i][k - i + 2] = d F_i / d X_k.
        let mut kf = vec![[[[0.0; 2]; 2]; 5]; n + 1];
        let add = |kf: &mut Vec<[Block; 5]>, i: usize, k: usize, m: Block, s: f64| {
            let off = k + 2 - i;
            for a in 0..2 {
                for b in 0..2 {
                    kf[i][off][a][b] += s * m[a][b];
                }
            }
        };
        let ds5 = self.ds.powi(5);
        for j in 1..n {
            let (c, ga, gb) = bend_terms(x, j);
            // gradient of c w.r.t. (X_{j-1}, X_j, X_{j+1})
            let g = [[-ga[0], -ga[1]], [ga[0] - gb[0], ga[1] - gb[1]], [gb[0], gb[1]]];
            // Hessian of c: c = a^T J b, J = [[0,1],[-1,0]]; d2c/da db = J, d2c/db da = J^T.
            // With a = X_j - X_{j-1}, b = X_{j+1} - X_j: da/dX = (-1, 1, 0), db/dX = (0, -1, 1).
            let da = [-1.0, 1.0, 0.0];
            let db = [0.0, -1.0, 1.0];
            let jm: Block = [[0.0, 1.0], [-1.0, 0.0]];
            let jt: Block = [[0.0, -1.0], [1.0, 0.0]];
            for p in 0..3 {
                for q in 0..3 {
                    let mut h = [[0.0; 2]; 2];
                    for r in 0..2 {
                        for s in 0..2 {
                            let hc = da[p] * db[q] * jm[r][s] + db[p] * da[q] * jt[r][s];
                            h[r][s] = (g[p][r] * g[q][s] + c * hc) / ds5;
                        }
                    }
                    // force = -gradient: d F / d X = -Hessian
                    add(&mut kf, j - 1 + p, j - 1 + q, h, -1.0);
                }
            }
        }
        for j in 0..n {
            let u = sub(x[j + 1], x[j]);
            let l = u[0].hypot(u[1]);
            let e = l / self.ds - 1.0;
            let mut k = [[0.0; 2]; 2];
            for a in 0..2 {
                for b in 0..2 {
                    let uu = u[a] * u[b] / (l * l);
                    let id = if a == b { 1.0 } else { 0.0 };
                    k[a][b] = self.ks * (uu / self.ds + e * (id - uu) / l);
                }
            }
            add(&mut kf, j + 1, j + 1, k, -1.0);
            add(&mut kf, j, j, k, -1.0);
            add(&mut kf, j, j + 1, k, 1.0);
            add(&mut kf, j + 1, j, k, 1.0);
        }
        if self.load == Load::Tip {
            let s = self.sigma / self.ds;
            let id: Block = [[1.0, 0.0], [0.0, 1.0]];
            add(&mut kf, n, n, id, -s);
            add(&mut kf, n, n - 1, id, s);
        }

        let v = self.velocity(x, sd);
        let mut blocks = vec![[[[0.0; 2]; 2]; 5]; n - 1];
        for i in 2..=n {
            let row = &mut blocks[i - 2];
            let w = self.weight(i);
            for (off, blk) in row.iter_mut().enumerate() {
                let k = i + off;
                if k < 4 || k - 2 > n {
                    continue;
                }
                for a in 0..2 {
                    for b in 0..2 {
                        blk[a][b] = -kf[i][off][a][b] / w;
                    }
                }
            }
            if self.load == Load::Distributed {
                // G_i = ... - f_i with f_i = -c (X_hi - X_lo)
                let (c, hi, lo) = self.follower_density(i);
                for (node, sgn) in [(hi, 1.0), (lo, -1.0)] {
                    if node >= 2 {
                        let off = node + 2 - i;
                        row[off][0][0] += sgn * c;
                        row[off][1][1] += sgn * c;
                    }
                }
            }
            let c = self.drag_matrix(x, i);
            let dc = self.drag_derivative(x, i, v[i]);
            let (hi, lo) = self.tangent_nodes(i);
            for a in 0..2 {
                for b in 0..2 {
                    row[2][a][b] += sd.gamma * c[a][b] * sd.alpha0 / sd.dt;
                }
            }
            for (node, sgn) in [(hi, 1.0), (lo, -1.0)] {
                if node < 2 {
                    continue;
                }
                let off = node + 2 - i;
                for a in 0..2 {
                    for b in 0..2 {
                        row[off][a][b] += sgn * sd.gamma * dc[a][b];
                    }
                }
            }
        }
        Banded { blocks }
    }
}

impl Banded {
    /// Triplets `(row, col, value)` of the whole pattern (zeros kept, so that the
    /// pattern never changes and a symbolic factorisation can be reused).
    pub fn triplets(&self) -> Vec<(usize, usize, f64)> {
        let m = self.blocks.len();
        let mut t = Vec::with_capacity(m * 20);
        for (ri, row) in self.blocks.iter().enumerate() {
            for (off, blk) in row.iter().enumerate() {
                let ci = ri + off;
                if ci < 2 || ci - 2 >= m {
                    continue;
                }
                let ci = ci - 2;
                for a in 0..2 {
                    for b in 0..2 {
                        t.push((2 * ri + a, 2 * ci + b, blk[a][b]));
                    }
                }
            }
        }
        t
    }

    /// The dense matrix (tests).
    #[cfg(test)]
    pub fn dense(&self) -> Vec<Vec<f64>> {
        let m = 2 * self.blocks.len();
        let mut d = vec![vec![0.0; m]; m];
        for (r, c, v) in self.triplets() {
            d[r][c] += v;
        }
        d
    }
}
