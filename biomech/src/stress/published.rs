//! Published tibia cross-sections (`section = published`): an equivalent elliptical annulus at each of five
//! stations that has the published mean area A and principal second moments I_max, I_min of adult tibiae,
//! rotated so that its second moments about the mediolateral and anteroposterior axes are the published
//! I_x, I_y; interpolated linearly along the shaft.
//!
//! # Data (`data/tibia_csg_bertsatos2025.csv`)
//!
//! Bertsatos, csg-toolkit 1.4.2 (its sample descriptives, from the csg-dataset of 946 adult tibiae): mean A,
//! I_x, I_y, I_min, I_max at 20, 35, 50, 65 and 80 % of the maximum length from the PROXIMAL end, sexes and
//! sides pooled. They are SOLID sections inside the periosteal contour (surface models, no medullary canal),
//! so A is the total (subperiosteal) area, not the cortical area, and the I's are those of the solid section.
//! The data set's frame is that of the tibia frame here: its x (towards the body's right) is ξ = ζ × η (ζ distal,
//! η anterior: ξ is the body's right on either leg) and its y is η, so its I_x = ∫y² = I_ξ and I_y = ∫x² = I_η.
//!
//! # What the data fix, and what they do not
//!
//! No angle and no product of inertia are in the data (the toolkit keeps the variables that differ between the
//! sexes; θ and I_xy do not). Four published means fix the tensor's three components: I_ξ + I_η = I_max + I_min
//! holds for each bone, and for the means to 0.43 % or better at every station (the outliers left out differ per
//! variable), which checks the data. The equivalent section keeps A, I_max and I_min exactly and takes its
//! principal angle from the other two,
//!
//! ```text
//! cos 2θ = (I_x − I_y) / (I_max − I_min),   I_ηξ = −(I_max − I_min)/2 · sin 2θ,
//! ```
//!
//! θ the angle of the I_max axis from the ξ axis towards +η; its I_ξ, I_η then differ from the published I_x,
//! I_y by half the trace mismatch. Two things the data do not give, and which are choices here:
//! * the SIGN of θ (and of I_ηξ): the data set pools left and right tibiae in one frame without mirroring
//!   them, so only |θ| is in it. The model takes θ ≥ 0 on a right tibia (the I_max axis from lateral towards
//!   anterior), mirrored on a left one (ξ is then medial, θ → −θ); `side = left` under the same loads is
//!   therefore the other sign, for comparison.
//! * θ is the angle of the section that has the MEAN second moments, not the mean of the bones' angles: with
//!   angles that vary between bones the mean I_x − I_y shrinks against the mean I_max − I_min, so |θ| of the
//!   mean section is biased towards 45°.
//!
//! # The equivalent annulus
//!
//! Outer semi-axes a (along the I_max axis) and b (across it), a similar hole k a, k b: A = π a b (1 − k²),
//! I_max = π a b³ (1 − k⁴)/4, I_min = π a³ b (1 − k⁴)/4. So b/a = √(I_max/I_min), and with
//! q = 4π √(I_max I_min) / A² (= 1 for a solid ellipse, the least any section can have),
//! k² = (q − 1)/(q + 1). The published q is 1.04–1.07: the tibia's triangular section holds its area a little
//! further out than an ellipse, and the small hole (1.8–3.5 % of the outer ellipse) carries that. The hole is
//! not the medullary canal. Between the stations A, I_max, I_min and θ are interpolated linearly in ζ/L; the
//! stations are taken at ζ/L = 0.20 … 0.80 of the joint-centre length L; outside 0.20–0.80 (no data: the
//! metaphyses) the section is that of the nearest station. The sections are the published ones, not scaled: the
//! bones of the data have a mean maximum length of 355.5 mm, this model's shank (knee to ankle centre) 442.8 mm,
//! 25 % longer (a bone scaled to it isometrically would have A 1.55 and I 2.4 times the published values).

use super::geometry::{self, P2};
use super::tibia::Side;
use super::StressError;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// The published data, embedded (`data/tibia_csg_bertsatos2025.csv`).
pub const CSV: &str = include_str!("../../../data/tibia_csg_bertsatos2025.csv");

/// One published station: fraction `s` of the length from the proximal end; SI units (m², m⁴).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PublishedStation {
    pub s: f64,
    /// Mean total (subperiosteal) area, m².
    pub area: f64,
    /// Mean I_x = ∫η² dA, about the mediolateral axis (the tibia frame's I_ξ), m⁴.
    pub i_x: f64,
    /// Mean I_y = ∫ξ² dA, about the anteroposterior axis (I_η), m⁴.
    pub i_y: f64,
    pub i_min: f64,
    pub i_max: f64,
}

/// The equivalent section's defining values: A (m²), I_max, I_min (m⁴) and θ (rad), the angle of the I_max
/// axis from +ξ towards +η on a right tibia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equivalent {
    pub s: f64,
    pub area: f64,
    pub i_max: f64,
    pub i_min: f64,
    pub theta: f64,
}

fn parse(csv: &str) -> Result<Vec<PublishedStation>, StressError> {
    let bad = |m: String| StressError::BadGeometry(format!("published tibia data: {m}"));
    let mut out = Vec::new();
    let mut lines = csv.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#'));
    let header: Vec<&str> = lines.next().ok_or_else(|| bad("no header".into()))?.split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).ok_or_else(|| bad(format!("no column {name}")));
    let (cs, ca, cx, cy, cn, cm) =
        (col("station_percent")?, col("area_mm2")?, col("ix_mm4")?, col("iy_mm4")?, col("imin_mm4")?, col("imax_mm4")?);
    for line in lines {
        let v: Vec<f64> =
            line.split(',').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|e| bad(format!("{line}: {e}")))?;
        let get = |c: usize| v.get(c).copied().ok_or_else(|| bad(format!("short row {line}")));
        out.push(PublishedStation {
            s: get(cs)? / 100.0,
            area: get(ca)? * 1e-6,
            i_x: get(cx)? * 1e-12,
            i_y: get(cy)? * 1e-12,
            i_min: get(cn)? * 1e-12,
            i_max: get(cm)? * 1e-12,
        });
    }
    if out.len() < 2 || out.windows(2).any(|w| !(w[1].s > w[0].s)) {
        return Err(bad("need at least two stations in increasing order".into()));
    }
    Ok(out)
}

impl Equivalent {
    /// The equivalent of a published station (checks the station's values).
    pub fn of(p: &PublishedStation) -> Result<Self, StressError> {
        let what = || format!("published tibia station at {:.0} %", 100.0 * p.s);
        if ![p.area, p.i_x, p.i_y, p.i_min, p.i_max].iter().all(|v| v.is_finite() && *v > 0.0) || !(p.i_max > p.i_min) {
            return Err(StressError::BadGeometry(format!("{}: need positive values with I_max > I_min: {p:?}", what())));
        }
        let c = (p.i_x - p.i_y) / (p.i_max - p.i_min);
        // |I_x − I_y| can exceed I_max − I_min only through the trace mismatch; more than 1 % is refused.
        if c.abs() > 1.0 + 1e-2 {
            return Err(StressError::BadGeometry(format!("{}: |I_x − I_y| > I_max − I_min", what())));
        }
        Ok(Equivalent { s: p.s, area: p.area, i_max: p.i_max, i_min: p.i_min, theta: 0.5 * c.clamp(-1.0, 1.0).acos() })
    }

    /// (I_η, I_ξ, I_ηξ) of the equivalent in the tibia frame of `side`, m⁴ (closed form, the rotated tensor).
    pub fn tensor(&self, side: Side) -> [f64; 3] {
        let th = self.signed_theta(side);
        let (mean, half) = ((self.i_max + self.i_min) / 2.0, (self.i_max - self.i_min) / 2.0);
        let (s2, c2) = (2.0 * th).sin_cos();
        [mean - half * c2, mean + half * c2, -half * s2]
    }

    /// θ in the frame of `side`: the left tibia is the mirror image (ξ → −ξ).
    pub fn signed_theta(&self, side: Side) -> f64 {
        match side {
            Side::Right => self.theta,
            Side::Left => -self.theta,
        }
    }

    /// Outer semi-axes (a along the I_max axis, b across it) and the hole's scale k.
    pub fn semi_axes(&self) -> Result<(f64, f64, f64), StressError> {
        let q = 4.0 * PI * (self.i_max * self.i_min).sqrt() / (self.area * self.area);
        if !(q >= 1.0) {
            return Err(StressError::DegenerateSection(format!(
                "published station at {:.0} %: 4π √(I_max I_min) / A² = {q} < 1, no elliptical annulus has it",
                100.0 * self.s
            )));
        }
        let k2 = (q - 1.0) / (q + 1.0);
        let ab = self.area / (PI * (1.0 - k2));
        let ratio = (self.i_max / self.i_min).sqrt();
        Ok(((ab / ratio).sqrt(), (ab * ratio).sqrt(), k2.sqrt()))
    }

    /// The annulus as rings of `n` vertices (`[η, ξ]`, m), outer and hole, centred at the origin: vertices equally
    /// spaced in the ellipse's parameter, on the ellipse scaled by [`polygon_scale`] so that the polygon's second
    /// moments are the ellipse's (a regular n-gon's second-moment tensor is isotropic, and the affine map to the
    /// ellipse carries it over); its area then agrees to O(n⁻⁴), 3e-10 relative at n = 360.
    pub fn rings(&self, side: Side, n: usize) -> Result<(Vec<P2>, Vec<P2>), StressError> {
        let (a, b, k) = self.semi_axes()?;
        let th = self.signed_theta(side);
        // The I_max axis is at θ from ξ towards η: at π/2 − θ from η towards ξ, the rotation of ellipse_ring.
        let rot = PI / 2.0 - th;
        let g = polygon_scale(n);
        Ok((geometry::ellipse_ring(g * a, g * b, [0.0, 0.0], rot, n), geometry::ellipse_ring(g * k * a, g * k * b, [0.0, 0.0], rot, n)))
    }
}

/// Scale of a regular n-gon's circumradius that gives it the polar second moment of its circle.
fn polygon_scale(n: usize) -> f64 {
    // A regular n-gon of circumradius R: J = n R⁴ sin(2π/n) (2 + cos(2π/n)) / 12; a circle's: π R⁴ / 2.
    let t = 2.0 * PI / n as f64;
    (6.0 * PI / (n as f64 * t.sin() * (2.0 + t.cos()))).powf(0.25)
}

/// The published stations, parsed once.
pub fn stations() -> Result<&'static [PublishedStation], StressError> {
    static DATA: OnceLock<Result<Vec<PublishedStation>, StressError>> = OnceLock::new();
    DATA.get_or_init(|| parse(CSV)).as_ref().map(|v| v.as_slice()).map_err(Clone::clone)
}

/// The equivalent section at `s = ζ/L`: linear between the stations, the nearest station's outside them.
pub fn equivalent_at(s: f64) -> Result<Equivalent, StressError> {
    let st = stations()?;
    let eq: Vec<Equivalent> = st.iter().map(Equivalent::of).collect::<Result<_, _>>()?;
    let last = eq.len() - 1;
    let s_c = s.clamp(eq[0].s, eq[last].s);
    let k = eq.windows(2).position(|w| s_c <= w[1].s).unwrap_or(last - 1);
    let (p, q) = (eq[k], eq[k + 1]);
    let f = (s_c - p.s) / (q.s - p.s);
    let lerp = |x: f64, y: f64| x + f * (y - x);
    Ok(Equivalent {
        s,
        area: lerp(p.area, q.area),
        i_max: lerp(p.i_max, q.i_max),
        i_min: lerp(p.i_min, q.i_min),
        theta: lerp(p.theta, q.theta),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stress::CrossSection;

    #[test]
    fn data_parse_and_the_trace_checks() {
        let st = stations().unwrap();
        assert_eq!(st.iter().map(|p| (p.s * 100.0).round() as i32).collect::<Vec<_>>(), [20, 35, 50, 65, 80]);
        for p in st {
            // I_x + I_y = I_max + I_min for every bone; for the means to 0.5 %.
            let tr = (p.i_x + p.i_y) / (p.i_max + p.i_min) - 1.0;
            assert!(tr.abs() < 5e-3, "{p:?} {tr}");
        }
    }

    #[test]
    fn the_annulus_polygon_has_the_published_values() {
        for p in stations().unwrap() {
            let e = Equivalent::of(p).unwrap();
            for side in [Side::Right, Side::Left] {
                let (outer, hole) = e.rings(side, 360).unwrap();
                let props = CrossSection::new(outer, vec![hole]).unwrap().properties();
                let [ie, ix, iex] = e.tensor(side);
                assert!((props.area / p.area - 1.0).abs() < 1e-6, "{p:?}");
                assert!((props.i_eta / ie - 1.0).abs() < 1e-6 && (props.i_xi / ix - 1.0).abs() < 1e-6);
                assert!((props.i_eta_xi / iex - 1.0).abs() < 1e-6, "{} {}", props.i_eta_xi, iex);
                // principal values from the polygon's tensor
                let (m, h) = ((props.i_eta + props.i_xi) / 2.0, ((props.i_xi - props.i_eta).powi(2) / 4.0 + props.i_eta_xi.powi(2)).sqrt());
                assert!(((m + h) / p.i_max - 1.0).abs() < 1e-6 && ((m - h) / p.i_min - 1.0).abs() < 1e-6);
                // the published I_x, I_y to half the trace mismatch (at most 0.53 %, I_y at 35 %)
                assert!((props.i_xi / p.i_x - 1.0).abs() < 6e-3 && (props.i_eta / p.i_y - 1.0).abs() < 6e-3);
            }
        }
    }

    #[test]
    fn interpolation_and_clamping() {
        let st = stations().unwrap();
        let a = equivalent_at(0.0).unwrap();
        assert_eq!(a.area, st[0].area);
        let z = equivalent_at(1.0).unwrap();
        assert_eq!(z.i_max, st[4].i_max);
        let mid = equivalent_at(0.275).unwrap();
        assert!((mid.area - (st[0].area + st[1].area) / 2.0).abs() < 1e-15);
    }
}
