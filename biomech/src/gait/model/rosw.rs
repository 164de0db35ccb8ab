//! The monolithic model's structured iteration matrix for the W-method (`MonolithicSolver::Rosw`,
//! [`crate::ode::rosw`]): where the stiffness sits (README, "Profile of the walk"), each tendon force's own rate
//! ∂(dF_t,k/dt)/∂F_t,k (a diagonal entry per muscle, to -51,000 1/s) and the skeleton's contact (the swing heel
//! after heel strike, ∂u̇/∂u and ∂u̇/∂q at the muscles' generalized forces held). W leaves out the couplings
//! between muscles and skeleton (the path velocities in dF_t/dt, the tendon forces in u̇) and the paths'
//! dependence on q: the W-method keeps its order with any W.

use serde::{Deserialize, Serialize};

use super::{GaitModel, NXM, N_MUSCLES};
use crate::gait::skeleton::{split, NQ, NX};
use crate::ode::rosw::WMatrix;

/// W = [[0, I, 0, 0], [A_q, A_u, 0, 0], [0, 0, diag d_a, 0], [0, 0, diag d_fa, diag d_ff]] in the order
/// (q, u, a, F_t); I − hγW is solved by an 8x8 LU (the skeleton's Schur complement) and scalars.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaitW {
    pub a_q: [[f64; NQ]; NQ],
    pub a_u: [[f64; NQ]; NQ],
    pub d_a: [f64; N_MUSCLES],
    pub d_fa: [f64; N_MUSCLES],
    pub d_ff: [f64; N_MUSCLES],
    /// ∂(dF_t/dt)/∂q and ∂(dF_t/dt)/∂u (the paths' length and speed in the tendon-force rates).
    pub c_q: [[f64; NQ]; N_MUSCLES],
    pub c_u: [[f64; NQ]; N_MUSCLES],
    /// Evaluations of the skeleton's accelerations and of all ten muscles this W took.
    #[serde(skip)]
    pub cost: (usize, usize),
    #[serde(skip)]
    lu: Option<([[f64; NQ]; NQ], [usize; NQ], f64)>,
}

fn lu8(mut a: [[f64; NQ]; NQ]) -> Option<([[f64; NQ]; NQ], [usize; NQ])> {
    let mut perm = [0; NQ];
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    for k in 0..NQ {
        let p = (k..NQ).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs())).unwrap_or(k);
        if !(a[p][k].is_finite() && a[p][k] != 0.0) {
            return None;
        }
        a.swap(k, p);
        perm.swap(k, p);
        for i in k + 1..NQ {
            let l = a[i][k] / a[k][k];
            a[i][k] = l;
            for j in k + 1..NQ {
                a[i][j] -= l * a[k][j];
            }
        }
    }
    Some((a, perm))
}

impl WMatrix<NXM> for GaitW {
    fn factor(&mut self, hg: f64) -> bool {
        let mut s = [[0.0; NQ]; NQ];
        for r in 0..NQ {
            for c in 0..NQ {
                s[r][c] = if r == c { 1.0 } else { 0.0 } - hg * self.a_u[r][c] - hg * hg * self.a_q[r][c];
            }
        }
        let scalars_ok = (0..N_MUSCLES).all(|k| {
            let (da, df) = (1.0 - hg * self.d_a[k], 1.0 - hg * self.d_ff[k]);
            da.is_finite() && da != 0.0 && df.is_finite() && df != 0.0
        });
        self.lu = lu8(s).filter(|_| scalars_ok).map(|(lu, p)| (lu, p, hg));
        self.lu.is_some()
    }

    fn solve(&self, b: &[f64; NXM]) -> [f64; NXM] {
        let (lu, perm, hg) = self.lu.as_ref().expect("factor before solve");
        let hg = *hg;
        let mut x = [0.0; NXM];
        // skeleton: (I − hγ A_u − (hγ)² A_q) x_u = b_u + hγ A_q b_q, x_q = b_q + hγ x_u
        let mut rhs = [0.0; NQ];
        for r in 0..NQ {
            rhs[r] = b[NQ + r] + hg * (0..NQ).map(|c| self.a_q[r][c] * b[c]).sum::<f64>();
        }
        let mut xu = [0.0; NQ];
        for i in 0..NQ {
            xu[i] = rhs[perm[i]] - (0..i).map(|j| lu[i][j] * xu[j]).sum::<f64>();
        }
        for i in (0..NQ).rev() {
            xu[i] = (xu[i] - (i + 1..NQ).map(|j| lu[i][j] * xu[j]).sum::<f64>()) / lu[i][i];
        }
        for r in 0..NQ {
            x[r] = b[r] + hg * xu[r];
            x[NQ + r] = xu[r];
        }
        for k in 0..N_MUSCLES {
            let xa = b[NX + k] / (1.0 - hg * self.d_a[k]);
            x[NX + k] = xa;
            let cx: f64 = (0..NQ).map(|c| self.c_q[k][c] * x[c] + self.c_u[k][c] * x[NQ + c]).sum();
            x[NX + N_MUSCLES + k] = (b[NX + N_MUSCLES + k] + hg * (self.d_fa[k] * xa + cx)) / (1.0 - hg * self.d_ff[k]);
        }
        x
    }
}

impl GaitModel {
    /// W at (y, excitations e) with f0 = f(t, y) there (forward differences, increments √ε max(|y_j|, 1e-5)
    /// as `ode::rosenbrock`'s): the skeleton block from 16 evaluations of its accelerations at the muscles'
    /// generalized forces of y (`velocity_only`: 8, the u columns; A_q = 0), the tendon-force diagonal and
    /// ∂(dF_t/dt)/∂a from two evaluations of the ten muscles at their paths of y (every F_t, then every a,
    /// perturbed at once: muscle k's rates depend on its own state only), ∂(da/dt)/∂a in closed form.
    pub(crate) fn gait_w(&self, y: &[f64; NXM], e: &[f64; N_MUSCLES], f0: &[f64; NXM], velocity_only: bool) -> GaitW {
        let sqrt_eps = f64::EPSILON.sqrt();
        let mut x = [0.0; NX];
        x.copy_from_slice(&y[..NX]);
        let (q, u) = split(&x);
        let poses = self.poses(&q);
        let (l, g) = self.geometry(&poses, |_| true);
        let mut f_t = [0.0; N_MUSCLES];
        for k in 0..N_MUSCLES {
            f_t[k] = y[NX + N_MUSCLES + k].max(0.0);
        }
        let q_ext = Self::q_from_gradients(&g, &f_t);
        let mut w = GaitW {
            a_q: [[0.0; NQ]; NQ],
            a_u: [[0.0; NQ]; NQ],
            d_a: [0.0; N_MUSCLES],
            d_fa: [0.0; N_MUSCLES],
            d_ff: [0.0; N_MUSCLES],
            c_q: [[0.0; NQ]; N_MUSCLES],
            c_u: [[0.0; NQ]; N_MUSCLES],
            cost: (0, 2),
            lu: None,
        };
        let first = if velocity_only { NQ } else { 0 };
        for c in first..NX {
            let d = sqrt_eps * x[c].abs().max(1e-5);
            let mut xp = x;
            xp[c] += d;
            w.cost.0 += 1;
            // a trial state outside the skeleton's domain (a heel too deep): that column left out
            let Ok(up) = self.skeleton.accelerations(&xp, &q_ext) else { continue };
            for r in 0..NQ {
                let v = (up[r] - f0[NQ + r]) / d;
                if c < NQ {
                    w.a_q[r][c] = v;
                } else {
                    w.a_u[r][c - NQ] = v;
                }
            }
        }
        for k in 0..N_MUSCLES {
            let s = Self::muscle_state(y, k, l[k]);
            let v: f64 = g[k].iter().zip(&u).map(|(a, b)| a * b).sum();
            let inputs = crate::muscle::MuscleInputs { u: e[k], l_mt: l[k], v_mt: v };
            let df0 = f0[NX + N_MUSCLES + k];
            let dfs = sqrt_eps * s.f_t.abs().max(1e-5);
            let mut sf = s;
            sf.f_t += dfs;
            w.d_ff[k] = (self.actuators[k].derivatives_total(&sf, &inputs).df_t - df0) / dfs;
            let das = sqrt_eps * s.a.abs().max(1e-5);
            let mut sa = s;
            sa.a += das;
            w.d_fa[k] = (self.actuators[k].derivatives_total(&sa, &inputs).df_t - df0) / das;
            let p = self.actuators[k].params();
            w.d_a[k] = -(p.beta + (1.0 - p.beta) * e[k].clamp(0.0, 1.0)) / p.tau_act;
            let dv = sqrt_eps * v.abs().max(1e-3);
            let mut iv = inputs;
            iv.v_mt += dv;
            let dfdv = (self.actuators[k].derivatives_total(&s, &iv).df_t - df0) / dv;
            let dl = sqrt_eps * l[k].abs().max(1e-5);
            let mut il = inputs;
            il.l_mt += dl;
            let dfdl = (self.actuators[k].derivatives_total(&s, &il).df_t - df0) / dl;
            for c in 0..NQ {
                w.c_u[k][c] = if dfdv.is_finite() { dfdv * g[k][c] } else { 0.0 };
                w.c_q[k][c] = if dfdl.is_finite() { dfdl * g[k][c] } else { 0.0 };
            }
        }
        w.cost.1 += 2;
        // the exact ∂(dF_t/dt)/∂q, the path speeds' change with q included (8 path evaluations)
        if std::env::var_os("ROSW_EXACT_CQ").is_some() {
            for c in 0..NQ {
                let d = sqrt_eps * q[c].abs().max(1e-5);
                let mut qp = q;
                qp[c] += d;
                let (lp, gp) = self.geometry(&self.poses(&qp), |_| true);
                w.cost.1 += 1;
                for k in 0..N_MUSCLES {
                    let s = Self::muscle_state(y, k, lp[k]);
                    let v: f64 = gp[k].iter().zip(&u).map(|(a, b)| a * b).sum();
                    let inputs = crate::muscle::MuscleInputs { u: e[k], l_mt: lp[k], v_mt: v };
                    let df = (self.actuators[k].derivatives_total(&s, &inputs).df_t - f0[NX + N_MUSCLES + k]) / d;
                    w.c_q[k][c] = if df.is_finite() { df } else { 0.0 };
                }
            }
        }
        for v in w.d_ff.iter_mut().chain(w.d_fa.iter_mut()) {
            if !v.is_finite() {
                *v = 0.0;
            }
        }
        w
    }
}

/// Diagnostic: the full finite-difference Jacobian as W (36 right-hand sides), dense LU.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DenseW {
    pub j: Vec<Vec<f64>>,
    #[serde(skip)]
    lu: Option<(Vec<Vec<f64>>, Vec<usize>)>,
}

impl DenseW {
    pub fn from_rhs(f: impl Fn(&[f64; NXM]) -> [f64; NXM], y: &[f64; NXM], f0: &[f64; NXM]) -> Self {
        let sqrt_eps = f64::EPSILON.sqrt();
        let mut j = vec![vec![0.0; NXM]; NXM];
        for c in 0..NXM {
            let d = sqrt_eps * y[c].abs().max(1e-5);
            let mut yp = *y;
            yp[c] += d;
            let fp = f(&yp);
            for r in 0..NXM {
                j[r][c] = if fp[r].is_finite() { (fp[r] - f0[r]) / d } else { 0.0 };
            }
        }
        // diagnostic masks: fs = dF_t/d(q,u), fq = dF_t/dq, fu = dF_t/du, sf = du'/dF_t, all = every off-block coupling
        let mask = std::env::var("ROSW_MASK").unwrap_or_default();
        for part in mask.split(',') {
            let (rows, cols): (std::ops::Range<usize>, std::ops::Range<usize>) = match part {
                "fs" => (NX + N_MUSCLES..NXM, 0..NX),
                "fq" => (NX + N_MUSCLES..NXM, 0..NQ),
                "fu" => (NX + N_MUSCLES..NXM, NQ..NX),
                "sf" => (NQ..NX, NX + N_MUSCLES..NXM),
                "uq" => (NQ..NX, 0..NQ),
                _ => continue,
            };
            for r in rows {
                for c in cols.clone() {
                    j[r][c] = 0.0;
                }
            }
        }
        if mask.contains("offdiag_f") {
            for r in NX + N_MUSCLES..NXM {
                for c in NX + N_MUSCLES..NXM {
                    if r != c {
                        j[r][c] = 0.0;
                    }
                }
            }
        }
        Self { j, lu: None }
    }
}

impl WMatrix<NXM> for DenseW {
    fn factor(&mut self, hg: f64) -> bool {
        let n = NXM;
        let mut a = vec![vec![0.0; n]; n];
        for r in 0..n {
            for c in 0..n {
                a[r][c] = if r == c { 1.0 } else { 0.0 } - hg * self.j[r][c];
            }
        }
        let mut perm: Vec<usize> = (0..n).collect();
        for k in 0..n {
            let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs())).unwrap_or(k);
            if !(a[p][k].is_finite() && a[p][k] != 0.0) {
                self.lu = None;
                return false;
            }
            a.swap(k, p);
            perm.swap(k, p);
            for i in k + 1..n {
                let l = a[i][k] / a[k][k];
                a[i][k] = l;
                for jj in k + 1..n {
                    a[i][jj] -= l * a[k][jj];
                }
            }
        }
        self.lu = Some((a, perm));
        true
    }

    fn solve(&self, b: &[f64; NXM]) -> [f64; NXM] {
        let (lu, perm) = self.lu.as_ref().expect("factor before solve");
        let n = NXM;
        let mut x = [0.0; NXM];
        for i in 0..n {
            x[i] = b[perm[i]] - (0..i).map(|j| lu[i][j] * x[j]).sum::<f64>();
        }
        for i in (0..n).rev() {
            x[i] = (x[i] - (i + 1..n).map(|j| lu[i][j] * x[j]).sum::<f64>()) / lu[i][i];
        }
        x
    }
}
