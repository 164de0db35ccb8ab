//! The musculotendon's equilibrium state for a given activation and path.

use super::*;

impl Muscle {
    /// Static equilibrium at activation `a`, path length and speed: the state in which fibre
    /// and tendon forces balance.
    ///
    /// The path speed is split by the rigid-tendon partition v_m = v_mt cos(alpha) (the
    /// fibre takes all of the path's motion; from l_m^2 = x^2 + l_w^2, dl_m/dt = cos(alpha)
    /// dx/dt). Then the tendon length rate v_mt - v_m/cos(alpha) is zero, so for the
    /// massless model dF_t/dt = 0 exactly, and for the with-mass model l''_m = 0 exactly;
    /// at v_mt = 0 this is exact static equilibrium.
    ///
    /// Unknown F~_t in [0, F~_t(rupture)]: the residual F~_t - cos(alpha) F~_fibre (with
    /// mass: plus the inertial term) is scanned on a grid for the first sign change from
    /// below, then refined to round-off by the crate's root finder ([`crate::roots`]). A non-positive residual at
    /// zero force means the fibre pushes (shortening faster than v0): the tendon is slack,
    /// F_t = 0. No sign change up to rupture is an error.
    pub fn equilibrium(&self, a: f64, inputs: &MuscleInputs) -> Result<MuscleState, MuscleError> {
        let u = self.check_inputs(inputs)?;
        let a = Self::check_activation(a)?;
        let p = &self.params;
        let (l_mt, v_mt) = (inputs.l_mt, inputs.v_mt);
        let with_mass = p.contraction == Contraction::WithMass;
        let a_eff = self.a_eff(a);
        // Residual in F~_t and the fibre it implies.
        let resid = |ft: f64| -> (f64, f64, f64) {
            let eps = self.tendon.length(ft);
            let x = l_mt - p.l_ts * (1.0 + eps);
            let (l_m, cos_a, _) = self.fibre_from_projection(x);
            let v_m = v_mt * cos_a;
            let ln = l_m / p.l0;
            let mut fm = a_eff * self.fl_eff(ln) * self.fv.eval(v_m / self.v0) + self.passive.force(ln);
            let mut r = ft - cos_a * fm;
            if with_mass {
                fm += p.b_m * v_m / p.f0;
                let tan2 = (1.0 - cos_a * cos_a) / (cos_a * cos_a);
                r = ft - cos_a * fm + p.mass * v_m * v_m * tan2 / (l_m * cos_a * p.f0);
            }
            (r, l_m, v_m)
        };
        let ft_max = self.f_rupture * (1.0 - 1e-12);
        let (r0, _, _) = resid(0.0);
        let ft = if r0 >= 0.0 {
            0.0
        } else {
            const N: usize = 200;
            let mut lo = (0.0, r0);
            let mut bracket = None;
            for i in 1..=N {
                let f = ft_max * i as f64 / N as f64;
                let (r, _, _) = resid(f);
                if !r.is_finite() {
                    return Err(MuscleError::NoEquilibrium { why: format!("non-finite force balance at F_t/F0 = {f}") });
                }
                if r >= 0.0 {
                    bracket = Some((lo, (f, r)));
                    break;
                }
                lo = (f, r);
            }
            let Some(((a0, ra), (b0, rb))) = bracket else {
                return Err(MuscleError::NoEquilibrium {
                    why: format!(
                        "the fibre force exceeds the tendon force up to the rupture strain 0.1 \
                         (F_t = {} N) at l_mt = {l_mt} m, v_mt = {v_mt} m/s, a = {a}",
                        self.f_rupture * p.f0
                    ),
                });
            };
            crate::roots::to_round_off(|f| resid(f).0, a0, b0, ra, rb)
        };
        let (_, l_m, v_m) = resid(ft);
        match p.contraction {
            Contraction::Massless => {
                let e = self.massless_eval(u, l_mt, v_mt, a, ft);
                if e.eps >= TENDON_RUPTURE_STRAIN {
                    return Err(MuscleError::TendonRupture { strain: e.eps });
                }
                Ok(MuscleState { a, f_t: ft * p.f0, l_m: e.l_m, v_m: e.v_m, l_mt })
            }
            Contraction::WithMass => Ok(MuscleState { a, f_t: ft * p.f0, l_m, v_m, l_mt }),
        }
    }
}
