//! A Rosenbrock W-method whose iteration matrix is the caller's: ROS34PW2 of Rang & Angermann (2005), "New
//! Rosenbrock W-methods of order 3 for partial differential algebraic equations of index 1", BIT 45:761-787.
//! Order 3 (embedded 2) for *any* matrix W in place of the Jacobian ∂f/∂y (the W-method order conditions),
//! L-stable, stiffly accurate, four stages and four right-hand sides per step. Why a W-method: the caller can
//! hand in a structured approximation of ∂f/∂y (block-diagonal, say, where the stiff modes are local) whose
//! solves (I − hγW) x = b are cheap for any h, so that neither a full finite-difference Jacobian nor an LU per
//! change of h is needed; the W-method conditions keep the order whatever W leaves out (stability only needs W
//! to capture the stiff part). ∂f/∂t is taken as 0 (the autonomised system with a zero t column in W: allowed
//! for a W-method, so the order stays 3 when f depends on t).

use differential_equations::ode::ODE;
use serde::{Deserialize, Serialize};

use super::{OdeError, OdeOptions, OdeStats, STRETCH};

thread_local! {
    /// prototype knob: a rejected step's error above which W is rebuilt (0: always)
    pub static REFRESH_ERR: std::cell::Cell<f64> = std::cell::Cell::new(std::env::var("ROSW_REFRESH_ERR").ok().and_then(|v| v.parse().ok()).unwrap_or(0.0));
}

/// An approximation W of ∂f/∂y that can solve (I − hγ W) x = b.
pub trait WMatrix<const N: usize> {
    /// Prepares the solves for `hg` = h γ; false if I − hγW is singular or not finite.
    fn factor(&mut self, hg: f64) -> bool;
    /// x with (I − hγ W) x = b, hγ the last `factor`'s.
    fn solve(&self, b: &[f64; N]) -> [f64; N];
}

/// The method's coefficients in Hairer & Wanner's transformed form (as `ode::Rosenbrock`):
///   (I/(hγ) − W) u_i = f(t + α_i h, y + Σ_j a_ij u_j) + Σ_j (c_ij/h) u_j,  y_new = y + Σ m_i u_i,
/// error estimate Σ e_i u_i; from the published (α_ij, γ_ij, b_i, b̂_i) by Γ = (γ_ij) (diagonal γ):
/// a = α Γ⁻¹, c = diag(1/γ) − Γ⁻¹, m = b Γ⁻¹, e = (b − b̂) Γ⁻¹.
#[derive(Debug, Clone, Copy)]
pub struct WTableau {
    pub stages: usize,
    /// 1/(order of the error estimate): the step-size exponent.
    pub inv_q: f64,
    pub gamma: f64,
    pub a: [[f64; 4]; 4],
    pub c: [[f64; 4]; 4],
    pub alpha: [f64; 4],
    pub m: [f64; 4],
    pub e: [f64; 4],
}

impl WTableau {
    /// The transformed form of a four-stage method given as (α, Γ, b, b̂) (Γ lower triangular, constant
    /// diagonal γ).
    pub fn from_published(stages: usize, inv_q: f64, alpha: [[f64; 4]; 4], gam: [[f64; 4]; 4], b: [f64; 4], bh: [f64; 4]) -> Self {
        // unused stages: identity rows (their coefficients are zero)
        let mut gam = gam;
        let g0 = gam[0][0];
        for (i, row) in gam.iter_mut().enumerate().skip(stages) {
            row[i] = g0;
        }
        // Γ⁻¹ by forward substitution
        let mut gi = [[0.0; 4]; 4];
        for j in 0..4 {
            for i in j..4 {
                let mut s = if i == j { 1.0 } else { 0.0 };
                for k in j..i {
                    s -= gam[i][k] * gi[k][j];
                }
                gi[i][j] = s / gam[i][i];
            }
        }
        let mut t = WTableau { stages, inv_q, gamma: gam[0][0], a: [[0.0; 4]; 4], c: [[0.0; 4]; 4], alpha: [0.0; 4], m: [0.0; 4], e: [0.0; 4] };
        for i in 0..4 {
            t.alpha[i] = alpha[i].iter().sum();
            for j in 0..i {
                t.a[i][j] = (0..4).map(|k| alpha[i][k] * gi[k][j]).sum();
                t.c[i][j] = -gi[i][j];
            }
            t.m[i] = (0..4).map(|k| b[k] * gi[k][i]).sum();
            t.e[i] = (0..4).map(|k| (b[k] - bh[k]) * gi[k][i]).sum();
        }
        t
    }

    /// ROS34PW2 (Rang & Angermann 2005, table values as in their paper, 17 digits).
    #[allow(clippy::excessive_precision)]
    pub fn ros34pw2() -> Self {
        const G: f64 = 4.358_665_215_084_590_0e-1;
        let alpha = [
            [0.0; 4],
            [8.717_330_430_169_180_1e-1, 0.0, 0.0, 0.0],
            [8.445_706_001_536_942_3e-1, -1.129_906_423_648_418_5e-1, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ];
        let gam = [
            [G, 0.0, 0.0, 0.0],
            [-8.717_330_430_169_180_1e-1, G, 0.0, 0.0],
            [-9.033_805_701_304_408_2e-1, 5.418_067_238_809_532_6e-2, G, 0.0],
            [2.421_238_070_609_534_6e-1, -1.223_250_583_904_514_7, 5.452_602_553_351_021_4e-1, G],
        ];
        let b = [2.421_238_070_609_534_6e-1, -1.223_250_583_904_514_7, 1.545_260_255_335_102_0, G];
        let bh = [3.781_090_314_581_936_9e-1, -9.604_229_221_242_317_8e-2, 0.5, 2.179_332_607_542_295_0e-1];
        Self::from_published(4, 1.0 / 3.0, alpha, gam, b, bh)
    }

    /// ROS2 of Verwer, Spee, Blom & Hundsdorfer (1999), "A second-order Rosenbrock method applied to
    /// photochemical dispersion problems", SIAM J. Sci. Comput. 20:1456-1480: order 2 for any W, L-stable,
    /// γ = 1 + 1/√2, α21 = 1, γ21 = −2γ, b = (1/2, 1/2); the error estimate against the first-order
    /// ŷ = y + k1 (b̂ = (1, 0)), as the paper's.
    pub fn ros2() -> Self {
        let g = 1.0 + std::f64::consts::FRAC_1_SQRT_2;
        let alpha = [[0.0; 4], [1.0, 0.0, 0.0, 0.0], [0.0; 4], [0.0; 4]];
        let gam = [[g, 0.0, 0.0, 0.0], [-2.0 * g, g, 0.0, 0.0], [0.0; 4], [0.0; 4]];
        Self::from_published(2, 0.5, alpha, gam, [0.5, 0.5, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
    }
}

/// What the W-method keeps from one call to the next: the step size to try next, the matrix W, how many
/// accepted steps it has served, and f at the last call's end (as `RkcMemory`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RoswMemory<W> {
    pub h_hint: f64,
    pub w: Option<W>,
    pub w_age: u32,
}

impl<W> Default for RoswMemory<W> {
    fn default() -> Self {
        Self { h_hint: 0.0, w: None, w_age: 0 }
    }
}

/// Integrates `ode` from `t0` to `t1 > t0` with the W-method `tab`, overwriting `y`; `f0` = f(t0, y) if the
/// caller has it. `make_w(t, y, f(t, y))` builds W (None: could not; the step is then retried a quarter as
/// long); it is built on the first step, after `w_steps` accepted steps, and after a rejected step (unless it
/// is fresh). Step control as `ode::rosenbrock` (safety 0.9, factors 0.2..6, no growth after a rejection,
/// error exponent 1/3). On error `y` and `mem` are left unchanged.
#[allow(clippy::too_many_arguments)]
pub fn integrate_rosw<const N: usize, F, W, MW>(
    tab: &WTableau,
    ode: &F,
    mut make_w: MW,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    f0: Option<[f64; N]>,
    opts: &OdeOptions,
    w_steps: u32,
    mem: &mut RoswMemory<W>,
) -> Result<OdeStats, OdeError>
where
    F: ODE<f64, [f64; N]>,
    W: WMatrix<N> + Clone,
    MW: FnMut(f64, &[f64; N], &[f64; N]) -> Option<W>,
{
    if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
        return Err(OdeError::BadInterval { t0, t1 });
    }
    if !(opts.rtol.is_finite() && opts.rtol > 0.0 && opts.atol.is_finite() && opts.atol > 0.0) {
        return Err(OdeError::BadTolerances { rtol: opts.rtol, atol: opts.atol });
    }
    let (rtol, atol, max_steps) = (opts.rtol, opts.atol, opts.max_steps);
    let mut stats = OdeStats::default();
    let eval = |t: f64, y: &[f64; N]| {
        let mut dy = [0.0; N];
        ode.diff(t, y, &mut dy);
        dy
    };
    let tiny = 10.0 * f64::EPSILON * t0.abs().max(t1.abs()).max(1.0);
    let h_max = t1 - t0;
    let mut h = if mem.h_hint.is_finite() && mem.h_hint > 0.0 { mem.h_hint.min(h_max) } else { h_max };
    let (mut t, mut yv) = (t0, *y);
    let mut w = mem.w.clone();
    let mut w_age = mem.w_age;
    let mut f0 = match f0 {
        Some(f) => f,
        None => {
            stats.f_evals += 1;
            eval(t, &yv)
        }
    };
    let mut h_free = h;
    let mut reject_last = false;
    let mut fresh = false;
    let mut factored = f64::NAN;
    let mut h_hint = mem.h_hint;
    let mut last_err = f64::INFINITY;
    loop {
        let refresh_on_reject = reject_last && !fresh && last_err > REFRESH_ERR.with(|c| c.get());
        if w.is_none() || w_age >= w_steps || refresh_on_reject {
            w = make_w(t, &yv, &f0);
            stats.jacobians += 1;
            w_age = 0;
            fresh = true;
            factored = f64::NAN;
        }
        let mut clipped = false;
        if t + STRETCH * h >= t1 {
            let h_new = t1 - t;
            if h_new.abs() <= tiny {
                break;
            }
            h_free = h_free.min(h);
            h = h_new;
            clipped = true;
        } else {
            h_free = h;
        }
        let hg = h * tab.gamma;
        let ok = match w.as_mut() {
            Some(_) if factored.to_bits() == hg.to_bits() => true,
            Some(wm) => {
                factored = hg;
                wm.factor(hg)
            }
            None => false,
        };
        let trial = if !ok || !f0.iter().all(|v| v.is_finite()) {
            factored = f64::NAN;
            None
        } else {
            let wm = w.as_ref().expect("factored");
            let mut u = [[0.0; N]; 4];
            for i in 0..tab.stages {
                let f = if i == 0 {
                    f0
                } else {
                    let mut yi = yv;
                    for (j, uj) in u.iter().enumerate().take(i) {
                        if tab.a[i][j] != 0.0 {
                            for r in 0..N {
                                yi[r] += tab.a[i][j] * uj[r];
                            }
                        }
                    }
                    stats.f_evals += 1;
                    eval(t + tab.alpha[i] * h, &yi)
                };
                // (I − hγW) u_i = hγ f + γ Σ_j c_ij u_j
                let mut b = [0.0; N];
                for r in 0..N {
                    let coupling: f64 = (0..i).map(|j| tab.c[i][j] * u[j][r]).sum();
                    b[r] = hg * f[r] + tab.gamma * coupling;
                }
                u[i] = wm.solve(&b);
            }
            let (mut y_new, mut e) = (yv, [0.0; N]);
            for r in 0..N {
                for i in 0..tab.stages {
                    y_new[r] += tab.m[i] * u[i][r];
                    e[r] += tab.e[i] * u[i][r];
                }
            }
            let mut sum = 0.0;
            for r in 0..N {
                let sc = atol + rtol * yv[r].abs().max(y_new[r].abs());
                sum += (e[r] / sc) * (e[r] / sc);
            }
            let err = (sum / N as f64).sqrt();
            (err.is_finite() && y_new.iter().all(|v| v.is_finite())).then_some((y_new, err))
        };
        match trial {
            Some((y_new, err)) if err <= 1.0 => {
                stats.accepted += 1;
                w_age += 1;
                fresh = false;
                let mut fac = (0.9 * err.max(1e-10).powf(-tab.inv_q)).clamp(0.2, 6.0);
                if reject_last {
                    fac = fac.min(1.0);
                }
                reject_last = false;
                t = if clipped { t1 } else { t + h };
                yv = y_new;
                let h_prop = h * fac;
                if (t1 - t).abs() <= tiny {
                    h_hint = if clipped { h_free.max(h_prop) } else { h_prop };
                    break;
                }
                h = h_prop;
                f0 = eval(t, &yv);
                stats.f_evals += 1;
            }
            other => {
                last_err = other.map_or(f64::INFINITY, |o| o.1);
                if std::env::var_os("ROSW_DEBUG").is_some() {
                    eprintln!("reject t={t:.5} h={h:.3e} err={:?} fresh={fresh}", other.map(|o| o.1));
                }
                stats.rejected += 1;
                reject_last = true;
                let fac = match other {
                    Some((_, err)) => (0.9 * err.powf(-tab.inv_q)).clamp(0.2, 1.0),
                    None => 0.25,
                };
                h *= fac;
                h_free = h_free.min(h);
            }
        }
        if stats.accepted + stats.rejected > max_steps {
            return Err(OdeError::StepLimit { max_steps, t0, t1, t });
        }
        if !(h.is_finite() && h > tiny) {
            return Err(OdeError::StepSize { t, h: Some(h) });
        }
    }
    *y = yv;
    mem.h_hint = h_hint;
    mem.w = w;
    mem.w_age = w_age;
    Ok(stats)
}
