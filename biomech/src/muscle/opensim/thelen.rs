//! Thelen (2003)'s curves as OpenSim 4.6 has them, after `OpenSim/Actuators/Thelen2003Muscle.cpp`
//! (class `Thelen2003Muscle`: `calcfse`, `calcfal`, `calcfpe`, `calcdlceN`, `calcfvInv` and their
//! derivatives). Normalised: force over F0, fibre length over l0, fibre velocity over
//! vmax l0 (lengthening positive), tendon strain (l_t - l_ts)/l_ts.

use serde::{Deserialize, Serialize};

use crate::muscle::MuscleError;

/// The constants Thelen2003Muscle exposes, under their OpenSim names; `Default` is OpenSim
/// 4.6's (`Thelen2003Muscle::constructProperties`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Thelen2003Constants {
    /// `FmaxTendonStrain`: tendon strain at F0 (OpenSim: 0.04).
    pub fmax_tendon_strain: f64,
    /// `FmaxMuscleStrain`: passive fibre strain at F0 (0.6).
    pub fmax_muscle_strain: f64,
    /// `KshapeActive`: width of the Gaussian active force-length curve (0.45).
    pub kshape_active: f64,
    /// `KshapePassive`: exponential shape of the passive force-length curve (5).
    pub kshape_passive: f64,
    /// `Af`: force-velocity shape factor (0.25).
    pub af: f64,
    /// `Flen`: eccentric force limit over a f_l F0 (1.4).
    pub flen: f64,
    /// `fv_linear_extrap_threshold`: fraction of Flen beyond which the inverse force-velocity
    /// curve is extended linearly (0.95).
    pub fv_linear_extrap_threshold: f64,
}

impl Default for Thelen2003Constants {
    fn default() -> Self {
        Self {
            fmax_tendon_strain: 0.04,
            fmax_muscle_strain: 0.6,
            kshape_active: 0.45,
            kshape_passive: 5.0,
            af: 0.25,
            flen: 1.4,
            fv_linear_extrap_threshold: 0.95,
        }
    }
}

/// Toe of the tendon curve: it ends at force `F_TOE` F0 with exponential shape `K_TOE`
/// (Thelen 2003, OpenSim's `calcfse`).
const F_TOE: f64 = 0.33;
const K_TOE: f64 = 3.0;

/// The curves fitted once from the constants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Thelen2003Curves {
    pub c: Thelen2003Constants,
    /// Strain at the end of the toe and the linear stiffness beyond it [F0 per unit strain].
    e_toe: f64,
    k_lin: f64,
    /// exp(KshapePassive) - 1.
    passive_den: f64,
}

fn check(name: &'static str, v: f64, ok: bool, why: &str) -> Result<(), MuscleError> {
    if ok && v.is_finite() {
        Ok(())
    } else {
        Err(MuscleError::InvalidParameter { name, value: v, why: why.to_string() })
    }
}

impl Thelen2003Curves {
    /// Validates the constants as Thelen2003Muscle's `extendFinalizeFromProperties` does (and
    /// bounds OpenSim leaves open where the curves overflow).
    pub fn new(c: Thelen2003Constants) -> Result<Self, MuscleError> {
        check("FmaxTendonStrain", c.fmax_tendon_strain, c.fmax_tendon_strain > 0.0, "must be > 0 (Thelen2003Muscle)")?;
        check("FmaxMuscleStrain", c.fmax_muscle_strain, c.fmax_muscle_strain > 0.0, "must be > 0 (Thelen2003Muscle)")?;
        check("KshapeActive", c.kshape_active, c.kshape_active > 0.0, "must be > 0 (Thelen2003Muscle)")?;
        check("KshapePassive", c.kshape_passive, c.kshape_passive > 0.0 && c.kshape_passive <= 100.0, "must be in (0, 100]")?;
        check("Af", c.af, c.af > 0.0, "must be > 0 (Thelen2003Muscle)")?;
        check("Flen", c.flen, c.flen > 1.0, "must be > 1 (Thelen2003Muscle)")?;
        check(
            "fv_linear_extrap_threshold",
            c.fv_linear_extrap_threshold,
            c.fv_linear_extrap_threshold > 1.0 / c.flen && c.fv_linear_extrap_threshold < 1.0,
            "must be in (1/Flen, 1) (Thelen2003Muscle: > 1/Flen; at 1 the extension starts at the asymptote)",
        )?;
        // The toe's end where the exponential's slope meets the linear part's, which reaches F0
        // at FmaxTendonStrain (C1): F_TOE K_TOE e^K/((e^K - 1) e_toe) = (1 - F_TOE)/(e0 - e_toe),
        // solved for e_toe (Thelen's paper rounds it to 0.609 e0).
        let ek = K_TOE.exp();
        let e_toe = F_TOE * K_TOE * ek * c.fmax_tendon_strain / ((1.0 - F_TOE) * (ek - 1.0) + F_TOE * K_TOE * ek);
        let k_lin = (1.0 - F_TOE) / (c.fmax_tendon_strain - e_toe);
        Ok(Self { c, e_toe, k_lin, passive_den: c.kshape_passive.exp() - 1.0 })
    }

    /// Tendon force over F0 at strain `eps` and its derivative d/d(eps).
    #[inline]
    pub fn tendon(&self, eps: f64) -> (f64, f64) {
        if eps > self.e_toe {
            (self.k_lin * (eps - self.e_toe) + F_TOE, self.k_lin)
        } else if eps > 0.0 {
            let e = (K_TOE * eps / self.e_toe).exp();
            let s = F_TOE / (K_TOE.exp() - 1.0);
            (s * (e - 1.0), s * K_TOE / self.e_toe * e)
        } else {
            (0.0, 0.0)
        }
    }

    /// Active force-length exp(-(l - 1)^2/KshapeActive) and its derivative.
    #[inline]
    pub fn active(&self, l: f64) -> (f64, f64) {
        let d = l - 1.0;
        let f = (-d * d / self.c.kshape_active).exp();
        (f, -2.0 * d / self.c.kshape_active * f)
    }

    /// Passive force-length (exp(KshapePassive (l - 1)/FmaxMuscleStrain) - 1)/(exp(KshapePassive) - 1)
    /// beyond l0, 0 below, and its derivative.
    #[inline]
    pub fn passive(&self, l: f64) -> (f64, f64) {
        if l > 1.0 {
            let k = self.c.kshape_passive / self.c.fmax_muscle_strain;
            let e = (k * (l - 1.0)).exp();
            ((e - 1.0) / self.passive_den, k * e / self.passive_den)
        } else {
            (0.0, 0.0)
        }
    }

    /// Thelen's eqs. (6)-(7) on one side of the isometric point: the denominator b of
    /// dl/dt = (0.25 + 0.75 a)(F - a f_l)/b at fibre force F (= a f_l f_v), and db/dF.
    #[inline]
    fn b(&self, afl: f64, f: f64) -> (f64, f64) {
        let (af, flen) = (self.c.af, self.c.flen);
        if f <= afl {
            (afl + f / af, 1.0 / af)
        } else {
            let k = (2.0 + 2.0 / af) / (flen - 1.0);
            (k * (afl * flen - f), -k)
        }
    }

    /// The normalised fibre velocity at activation `a` (clamped), active force-length `fal` and
    /// active fibre force `f` = a f_l f_v (over F0), with its derivative d/dF: eqs. (6)-(7)
    /// between F = 0 and `fv_linear_extrap_threshold` x Flen a f_l, extended linearly beyond
    /// both (OpenSim's `calcdlceN` and `calcDdlceDaFalFv`).
    #[inline]
    pub fn velocity(&self, a: f64, fal: f64, f: f64) -> (f64, f64) {
        let afl = a * fal;
        let c = 0.25 + 0.75 * a;
        let f_ecc = self.c.fv_linear_extrap_threshold * self.c.flen * afl;
        let at = |f0: f64| {
            let (b, db) = self.b(afl, f0);
            (c * (f0 - afl) / b, c / b - c * (f0 - afl) / (b * b) * db)
        };
        if f > 0.0 && f < f_ecc {
            at(f)
        } else {
            let f0 = if f <= 0.0 { 0.0 } else { f_ecc };
            let (v0, dv) = at(f0);
            (v0 + dv * (f - f0), dv)
        }
    }

    /// Which smooth piece of the curves (strain `eps`, normalised fibre length `l`, a f_l `afl`, active fibre force
    /// `f`) are on, as bits: tendon 0 slack, 1 toe, 2 linear; passive force on (4); the velocity 0 below F = 0,
    /// 8 concentric, 16 eccentric, 24 beyond the linear extension's start. The curves' slopes jump between pieces.
    #[cfg(test)]
    pub(crate) fn piece(&self, eps: f64, l: f64, afl: f64, f: f64) -> u8 {
        let tendon = if eps > self.e_toe {
            2
        } else if eps > 0.0 {
            1
        } else {
            0
        };
        let passive = if l > 1.0 { 4 } else { 0 };
        let f_ecc = self.c.fv_linear_extrap_threshold * self.c.flen * afl;
        let velocity = if f <= 0.0 {
            0
        } else if f <= afl {
            8
        } else if f < f_ecc {
            16
        } else {
            24
        };
        tendon | passive | velocity
    }

    /// (∂v/∂f_l, ∂v/∂a) of [`Self::velocity`] at fixed F in closed form between F = 0 and the linear extension's start
    /// (the side of the isometric point `velocity` takes); `None` beyond, where the extension's start and slope move
    /// with a f_l.
    #[inline]
    pub fn velocity_slopes(&self, a: f64, fal: f64, f: f64) -> Option<(f64, f64)> {
        let afl = a * fal;
        let c = 0.25 + 0.75 * a;
        let flen = self.c.flen;
        if !(f > 0.0 && f < self.c.fv_linear_extrap_threshold * flen * afl) {
            return None;
        }
        // v = c (F - a f_l)/b: b = a f_l + F/Af concentric, k (a f_l Flen - F) eccentric
        let (b, _) = self.b(afl, f);
        let db_dafl = if f <= afl { 1.0 } else { (2.0 + 2.0 / self.c.af) / (flen - 1.0) * flen };
        let dv_dafl = c * (-b - (f - afl) * db_dafl) / (b * b);
        Some((a * dv_dafl, 0.75 * (f - afl) / b + fal * dv_dafl))
    }

    /// Functions of (strain `eps`, normalised fibre length `l`, a f_l `afl`, active fibre force `f`) that change sign where
    /// a curve's slope jumps: the tendon going slack (eps = 0), the passive force setting in (l = 1) and the isometric
    /// point of the velocity (f = a f_l: dv/dF halves there, 1/(5 a f_l) to 1/(10 a f_l) with OpenSim's Af and Flen).
    /// The other joints between pieces (toe to linear, F = 0, the linear extension) are C1 by construction.
    #[inline]
    pub(crate) fn kinks(&self, eps: f64, l: f64, afl: f64, f: f64) -> [f64; 3] {
        [eps, l - 1.0, f - afl]
    }

    /// The force-velocity multiplier f_v at normalised velocity `v`: the exact inverse of
    /// [`Self::velocity`] (OpenSim's `calcfvInv` finds it by Newton's method to 1e-8), and, as
    /// there, at least 0.
    pub fn fv_inverse(&self, a: f64, fal: f64, v: f64) -> f64 {
        let afl = a * fal;
        let c = 0.25 + 0.75 * a;
        let (af, flen) = (self.c.af, self.c.flen);
        let f_ecc = self.c.fv_linear_extrap_threshold * flen * afl;
        let (v_ecc, dv_ecc) = self.velocity(a, fal, f_ecc);
        let (v_con, dv_con) = self.velocity(a, fal, 0.0);
        let k = (2.0 + 2.0 / af) / (flen - 1.0);
        let f = if v <= v_con {
            (v - v_con) / dv_con
        } else if v <= 0.0 {
            // v (afl + F/af) = c (F - afl)
            afl * (c + v) / (c - v / af)
        } else if v < v_ecc {
            // v k (afl flen - F) = c (F - afl)
            afl * (c + k * flen * v) / (c + k * v)
        } else {
            f_ecc + (v - v_ecc) / dv_ecc
        };
        (f / afl).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curves() -> Thelen2003Curves {
        Thelen2003Curves::new(Thelen2003Constants::default()).unwrap()
    }

    #[test]
    fn tendon_is_c1_and_reaches_f0_at_fmax_tendon_strain() {
        let t = curves();
        let e0 = t.c.fmax_tendon_strain;
        assert!((t.tendon(e0).0 - 1.0).abs() < 1e-14);
        // Thelen's rounded toe end, 0.609 e0.
        assert!((t.e_toe / e0 - 0.609).abs() < 1e-3, "{}", t.e_toe / e0);
        let (lo, hi) = (t.tendon(t.e_toe * (1.0 - 1e-12)), t.tendon(t.e_toe * (1.0 + 1e-12)));
        assert!((lo.0 - hi.0).abs() < 1e-10 && (lo.1 - hi.1).abs() < 1e-9 * hi.1, "{lo:?} {hi:?}");
    }

    #[test]
    fn passive_reaches_f0_at_fmax_muscle_strain() {
        let t = curves();
        assert!((t.passive(1.0 + t.c.fmax_muscle_strain).0 - 1.0).abs() < 1e-14);
        assert_eq!(t.passive(0.9), (0.0, 0.0));
    }

    #[test]
    fn velocity_is_continuous_and_inverted_exactly() {
        let t = curves();
        for &a in &[0.01, 0.3, 1.0] {
            for &fal in &[0.2, 1.0] {
                let afl = a * fal;
                // Isometric at F = a f_l; -(0.25 + 0.75 a) at F = 0.
                assert!(t.velocity(a, fal, afl).0.abs() < 1e-15);
                assert!((t.velocity(a, fal, 0.0).0 + 0.25 + 0.75 * a).abs() < 1e-14);
                for k in 0..=60 {
                    let f = afl * (-0.2 + 1.8 * k as f64 / 60.0);
                    let (v, dv) = t.velocity(a, fal, f);
                    assert!(dv > 0.0);
                    let fv = t.fv_inverse(a, fal, v);
                    assert!((fv - (f / afl).max(0.0)).abs() < 1e-10, "a {a} fal {fal} f {f}: {fv}");
                    let h = 1e-7 * afl;
                    let num = (t.velocity(a, fal, f + h).0 - t.velocity(a, fal, f - h).0) / (2.0 * h);
                    // Thelen's curve has kinks at F = 0, a f_l and the extrapolation threshold.
                    if (f.abs() > 2.0 * h) && ((f - afl).abs() > 2.0 * h) {
                        assert!((num - dv).abs() < 1e-5 * dv, "a {a} f {f}: {num} vs {dv}");
                    }
                }
            }
        }
    }
}
