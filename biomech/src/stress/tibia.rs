//! Parametric tibia: a hollow rounded-triangle cross-section whose size, shape and cortical
//! thickness vary along the bone.
//!
//! # Outer contour
//!
//! In section coordinates (η anterior, ξ = ζ × η), with t the polar angle measured from anterior,
//!
//! ```text
//! ρ(t) = 1 + e cos 3t,     η = α ρ(t) cos t,     ξ = β ρ(t) sin t
//! ```
//!
//! a three-lobed "rounded triangle": lobes at t = 0 (the anterior crest) and t = ±120° (the medial
//! border and the interosseous border), flat faces at ±60° (the anteromedial and anterolateral
//! surfaces) and 180° (the posterior surface), which is the textbook triangular shape of the tibial
//! shaft. `e` (the triangularity) goes to 0 at the ends, where the metaphyses are oval. The AP
//! extent is exactly 2α (ρ(0) + ρ(π) = 2), so α = D_ap/2; β is set numerically so that the ML
//! extent is D_ml. The contour is symmetric about the η axis: the real medial/lateral asymmetry of
//! the shaft is not modelled.
//!
//! # Medullary canal
//!
//! An ellipse centred at the middle of the AP extent (η = α e) on the η axis, with the aspect ratio
//! of (D_ap − 2t_c) : (D_ml − 2t_c), as large as possible (at most those semi-axes) while leaving a
//! wall of at least t_c everywhere: t_c is the MINIMUM cortical thickness, reached at one or more
//! points; the wall is thicker in the lobes (anterior crest and borders), as in real tibiae.
//! (Section construction fails with [`StressError::DegenerateSection`] if no canal fits.)
//! Trabecular bone in the metaphyses is ignored (hollow shell), as in a plain cortical beam model.
//!
//! # Dimensions (stations along s = ζ/L, linear interpolation between them)
//!
//! | s | D_ap mm | D_ml mm | t_c mm | e |
//! |---|---|---|---|---|
//! | 0.00 | 48 | 76 | 1.5 | 0.00 |
//! | 0.08 | 42 | 60 | 2.0 | 0.03 |
//! | 0.20 | 33 | 30 | 3.5 | 0.08 |
//! | 0.35 | 30 | 23 | 4.5 | 0.10 |
//! | 0.50 | 29 | 22 | 5.0 | 0.10 |
//! | 0.65 | 27 | 22 | 4.5 | 0.08 |
//! | 0.80 | 26 | 25 | 3.5 | 0.04 |
//! | 0.92 | 32 | 36 | 2.0 | 0.02 |
//! | 1.00 | 36 | 44 | 1.5 | 0.00 |
//!
//! Sources and choices:
//! * Proximal end (s = 0): tibial-plateau ML about 76–80 mm and AP about 48–54 mm in adult men, from
//!   CT and cadaver morphometry for knee arthroplasty (Cheng et al. 2009, Kwak et al. 2007, Mensch &
//!   Amstutz 1975, as tabulated in PMC9703208, Table 5). We use 76 × 48 mm.
//! * Midshaft: AP about 30 mm and ML about 22 mm outer diameter with a 4–6 mm cortex (the brief's
//!   typical adult values; consistent with the pQCT trends of Capozza et al. 2010, J Anat 216:470,
//!   in which cortical area and thickness peak in the middle third of the shaft and fall towards the
//!   thin-shelled metaphyses, while the total area grows towards both ends).
//! * Distal end (s = 1): the plafond articulates with a talar dome about 28–30 mm wide
//!   (Hayes et al. 2006, 3D-CT, PMC1888582); with the medial malleolus the distal tibia is wider.
//!   The 44 × 36 mm is OUR CHOICE of that order, as are the intermediate stations, the 1.5 mm
//!   metaphyseal cortex and the triangularity values (chosen so that the shaft looks like a tibia
//!   and the canal stays inside the cortex).
//!
//! Length: the default is the shank segment length 0.4428 m of REFERENCE-DATA.md section 3 (Winter's
//! data via gait2d, knee joint centre to ankle joint centre). The bone is modelled as spanning joint
//! centre to joint centre, so that the joint loads act at its ends C_1 and C_n; the anatomical tibia
//! (plateau to plafond) is about the same length (typical adult 0.36–0.43 m).

use super::geometry::P2;
use super::section::{BuiltSection, CrossSection};
use super::StressError;
use serde::{Deserialize, Serialize};

/// Which leg: decides whether +ξ is lateral (right) or medial (left). See the module docs of
/// [`crate::stress`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Side {
    #[default]
    Right,
    Left,
}

/// One station of the parametric shape at `s = ζ/L`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Station {
    /// Fraction of the length from the proximal end (0) to the distal end (1).
    pub s: f64,
    /// Outer anteroposterior extent D_ap, m.
    pub ap: f64,
    /// Outer mediolateral extent D_ml, m.
    pub ml: f64,
    /// Cortical thickness t_c, m.
    pub cortex: f64,
    /// Triangularity e of the outer contour (0 = ellipse); e ≤ 0.1 keeps it convex
    /// (the curvature of ρ = 1 + e cos 3t changes sign at the flat faces when e > 1/10).
    pub triangularity: f64,
}

const fn st(s: f64, ap_mm: f64, ml_mm: f64, t_mm: f64, e: f64) -> Station {
    Station { s, ap: ap_mm * 1e-3, ml: ml_mm * 1e-3, cortex: t_mm * 1e-3, triangularity: e }
}

/// The default stations (see the table in the module docs).
pub const DEFAULT_STATIONS: [Station; 9] = [
    st(0.00, 48.0, 76.0, 1.5, 0.00),
    st(0.08, 42.0, 60.0, 2.0, 0.03),
    st(0.20, 33.0, 30.0, 3.5, 0.08),
    st(0.35, 30.0, 23.0, 4.5, 0.10),
    st(0.50, 29.0, 22.0, 5.0, 0.10),
    st(0.65, 27.0, 22.0, 4.5, 0.08),
    st(0.80, 26.0, 25.0, 3.5, 0.04),
    st(0.92, 32.0, 36.0, 2.0, 0.02),
    st(1.00, 36.0, 44.0, 1.5, 0.00),
];

/// Largest triangularity e: above 1/10 the curvature of ρ = 1 + e cos 3t changes sign at the flat
/// faces and the outer contour is no longer convex.
pub const MAX_TRIANGULARITY: f64 = 0.1;

/// Default bone length: the shank segment length, knee to ankle joint centre (REFERENCE-DATA.md §3), m.
pub const DEFAULT_LENGTH: f64 = 0.4428;

/// The shape of the cross-sections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub enum SectionShape {
    /// The parametric hollow rounded triangle of the module docs, from [`TibiaGeometry::stations`]
    /// (symmetric about η: I_ηξ = 0 at every section).
    #[default]
    Parametric,
    /// One polygonal section, the same all along the bone (a prismatic beam): the outer contour and any
    /// holes as rings of `[η, ξ]` vertices in m, in the frame of the tibia (η anterior, ξ = ζ × η), any
    /// orientation, placed anywhere (the section is centred on its centroid). For sections given as data,
    /// e.g. the closed-form unsymmetric sections of the tests; checked by [`CrossSection::checked_built`]
    /// (a simple polygon with a positive area, holes inside).
    Polygon { outer: Vec<P2>, holes: Vec<Vec<P2>> },
    /// The published adult tibia of [`super::published`]: at 20–80 % of the length an elliptical annulus with the
    /// published mean area and principal second moments, its principal axes at the angle the published I_x, I_y
    /// give (I_ηξ ≠ 0, its size varying along the shaft), interpolated between the stations; the nearest
    /// station's section beyond them.
    Published,
}

/// The tibia: its length, side and cross-sections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TibiaGeometry {
    /// Length L from C_1 (knee joint centre) to C_n (ankle joint centre), m.
    pub length: f64,
    pub side: Side,
    /// Which cross-sections: the parametric shape (default) or a polygon.
    #[serde(default)]
    pub shape: SectionShape,
    /// Stations in increasing `s`, the first at s = 0 and the last at s = 1.
    pub stations: Vec<Station>,
    /// Vertices of the outer contour and of the canal polygon.
    pub n_outer: usize,
    pub n_inner: usize,
}

impl Default for TibiaGeometry {
    fn default() -> Self {
        TibiaGeometry {
            length: DEFAULT_LENGTH,
            side: Side::Right,
            shape: SectionShape::Parametric,
            stations: DEFAULT_STATIONS.to_vec(),
            n_outer: 360,
            n_inner: 180,
        }
    }
}

impl TibiaGeometry {
    /// The default tibia with another length (the cross-section dimensions are not scaled).
    pub fn with_length(length: f64) -> Self {
        TibiaGeometry { length, ..Default::default() }
    }

    /// The default tibia's length and side with one polygonal section all along it ([`SectionShape::Polygon`]).
    pub fn prismatic(length: f64, outer: Vec<P2>, holes: Vec<Vec<P2>>) -> Self {
        TibiaGeometry { length, shape: SectionShape::Polygon { outer, holes }, ..Default::default() }
    }

    /// Checks the length, the stations and the polygon resolution (the parametric shape), or that the
    /// polygon is a valid section ([`SectionShape::Polygon`]).
    pub fn validate(&self) -> Result<(), StressError> {
        if !self.length.is_finite() {
            return Err(StressError::NonFinite("bone length".into()));
        }
        if !(self.length > 0.0) {
            return Err(StressError::BadLength(self.length));
        }
        if let SectionShape::Polygon { outer, holes } = &self.shape {
            return polygon_section(outer, holes).map(|_| ());
        }
        if self.shape == SectionShape::Published {
            if self.n_outer < 8 {
                return Err(StressError::BadGeometry(format!(
                    "polygon resolution {} vertices is too coarse (need at least 8)",
                    self.n_outer
                )));
            }
            // the embedded data and every station's equivalent section
            for p in super::published::stations()? {
                super::published::Equivalent::of(p)?.semi_axes()?;
            }
            return Ok(());
        }
        if self.n_outer < 8 || self.n_inner < 8 {
            return Err(StressError::BadGeometry(format!(
                "polygon resolution {} / {} vertices is too coarse (need at least 8)",
                self.n_outer, self.n_inner
            )));
        }
        let n = self.stations.len();
        if n < 2 {
            return Err(StressError::BadGeometry(format!("{n} shape stations (need at least 2)")));
        }
        for (i, s) in self.stations.iter().enumerate() {
            if ![s.s, s.ap, s.ml, s.cortex, s.triangularity].iter().all(|v| v.is_finite()) {
                return Err(StressError::NonFinite(format!("shape station {i}")));
            }
            // e <= 0.1 keeps the outer contour convex, which the canal's construction needs.
            if !(s.ap > 0.0 && s.ml > 0.0 && s.cortex > 0.0 && (0.0..=MAX_TRIANGULARITY).contains(&s.triangularity)) {
                return Err(StressError::BadGeometry(format!(
                    "shape station {i}: need D_ap, D_ml, t_c > 0 and 0 <= e <= {MAX_TRIANGULARITY}, got {s:?}"
                )));
            }
            if 2.0 * s.cortex >= s.ap.min(s.ml) {
                return Err(StressError::DegenerateSection(format!(
                    "shape station {i}: cortex {} m leaves no canal in a {} x {} m section",
                    s.cortex, s.ap, s.ml
                )));
            }
        }
        if self.stations[0].s != 0.0 || self.stations[n - 1].s != 1.0 || self.stations.windows(2).any(|w| !(w[1].s > w[0].s)) {
            return Err(StressError::BadGeometry("shape stations must run in increasing s from 0 to 1".into()));
        }
        Ok(())
    }

    /// Shape parameters at `zeta` (m from the proximal end), interpolated linearly.
    pub fn station_at(&self, zeta: f64) -> Station {
        let s = (zeta / self.length).clamp(0.0, 1.0);
        let st = &self.stations;
        // Unvalidated geometry: no panic, and a zero station makes section_at fail cleanly.
        match st.len() {
            0 => return Station { s, ap: 0.0, ml: 0.0, cortex: 0.0, triangularity: 0.0 },
            1 => return Station { s, ..st[0] },
            _ => {}
        }
        let k = st.windows(2).position(|w| s <= w[1].s).unwrap_or(st.len() - 2);
        let (a, b) = (st[k], st[k + 1]);
        let f = (s - a.s) / (b.s - a.s);
        let lerp = |x: f64, y: f64| x + f * (y - x);
        Station {
            s,
            ap: lerp(a.ap, b.ap),
            ml: lerp(a.ml, b.ml),
            cortex: lerp(a.cortex, b.cortex),
            triangularity: lerp(a.triangularity, b.triangularity),
        }
    }

    /// Outer and inner contour at a station, before re-centring on the centroid.
    pub fn contours(&self, p: &Station) -> (Vec<P2>, Vec<P2>) {
        self.contours_with(p, &ShapeTables::new(self))
    }

    /// [`TibiaGeometry::contours`] with the angle tables computed once for every section.
    fn contours_with(&self, p: &Station, tables: &ShapeTables) -> (Vec<P2>, Vec<P2>) {
        let e = p.triangularity;
        let outer: Vec<P2> = tables
            .outer
            .iter()
            .map(|&(cos_t, sin_t, cos_3t)| {
                let rho = 1.0 + e * cos_3t;
                [rho * cos_t, rho * sin_t]
            })
            .collect();
        // The largest |ξ| of the unit contour, in four running maxima (one was a chain of dependent
        // NaN-aware maxima, 40 % of the contour's time); a maximum is one of the values, in any order.
        let mut lanes = [0.0_f64; 4];
        for chunk in outer.chunks(4) {
            for (m, u) in lanes.iter_mut().zip(chunk) {
                let v = u[1].abs();
                *m = if v > *m { v } else { *m };
            }
        }
        let half_width = lanes.iter().fold(0.0_f64, |m, &v| m.max(v));
        let mut outer = outer;
        let (alpha, beta) = (p.ap / 2.0, p.ml / (2.0 * half_width));
        for u in outer.iter_mut() {
            *u = [alpha * u[0], beta * u[1]];
        }
        // Canal: the largest ellipse of aspect (D_ap − 2t_c) : (D_ml − 2t_c), centred at the middle of
        // the AP extent, that leaves at least t_c of wall. Concentric offsets of an ellipse are not
        // ellipses, so the plain semi-axes (D/2 − t_c) would thin the wall below t_c between the axes.
        let centre = [alpha * e, 0.0];
        let (ai, bi) = (p.ap / 2.0 - p.cortex, p.ml / 2.0 - p.cortex);
        // k <= 0: no canal fits; the empty ring then fails the section with DegenerateSection.
        let k = canal_scale(&outer, centre, ai, bi, p.cortex).clamp(0.0, 1.0);
        // geometry::ellipse_ring(k ai, k bi, centre, 0, n_inner), from the table.
        let (a, b) = (k * ai, k * bi);
        let (sr, cr) = 0.0_f64.sin_cos();
        let inner = tables
            .inner
            .iter()
            .map(|&(cos_t, sin_t)| {
                let (u, v) = (a * cos_t, b * sin_t);
                [centre[0] + cr * u - sr * v, centre[1] + sr * u + cr * v]
            })
            .collect();
        (outer, inner)
    }

    /// The cross-section at `zeta` (m from the proximal end), centred on its centroid.
    pub fn section_at(&self, zeta: f64) -> Result<CrossSection, StressError> {
        self.section_with(zeta, &ShapeTables::new(self)).map(|b| b.section)
    }

    /// [`TibiaGeometry::section_at`] with its properties, the angle tables given.
    pub(crate) fn section_with(&self, zeta: f64, tables: &ShapeTables) -> Result<BuiltSection, StressError> {
        if !zeta.is_finite() {
            return Err(StressError::NonFinite("section position ζ".into()));
        }
        if let SectionShape::Polygon { outer, holes } = &self.shape {
            // the length checked as validate does; the polygon's checks are those of building it
            if !self.length.is_finite() {
                return Err(StressError::NonFinite("bone length".into()));
            }
            if !(self.length > 0.0) {
                return Err(StressError::BadLength(self.length));
            }
            super::count::add(&super::count::SECTIONS, 1);
            return polygon_section(outer, holes);
        }
        self.validate()?;
        if self.shape == SectionShape::Published {
            super::count::add(&super::count::SECTIONS, 1);
            let e = super::published::equivalent_at(zeta / self.length)?;
            let (outer, hole) = e.rings(self.side, self.n_outer)?;
            // a similar hole (k < 1) inside the outer ellipse: nested by construction
            return CrossSection::nested_built(outer, vec![hole]).map_err(|e| match e {
                StressError::DegenerateSection(m) => {
                    StressError::DegenerateSection(format!("published tibia section at ζ = {zeta:.4} m: {m}"))
                }
                other => other,
            });
        }
        let p = self.station_at(zeta);
        super::count::add(&super::count::SECTIONS, 1);
        let (outer, inner) = self.contours_with(&p, tables);
        // The canal lies inside the outer contour with a wall of at least t_c > 0 (canal_scale; validate
        // leaves room for it), so the containment check of CrossSection::new is not needed.
        CrossSection::nested_built(outer, vec![inner]).map_err(|e| match e {
            StressError::DegenerateSection(m) => StressError::DegenerateSection(format!("tibia section at ζ = {zeta:.4} m: {m}")),
            other => other,
        })
    }
}

/// The section of [`SectionShape::Polygon`], its errors naming it.
fn polygon_section(outer: &[P2], holes: &[Vec<P2>]) -> Result<BuiltSection, StressError> {
    CrossSection::checked_built(outer.to_vec(), holes.to_vec()).map_err(|e| match e {
        StressError::DegenerateSection(m) => StressError::DegenerateSection(format!("section polygon: {m}")),
        other => other,
    })
}

/// The angles of the contours' vertices, the same for every section: (cos t, sin t, cos 3t) at the outer
/// contour's t_i = 2π i / n_outer and (cos t, sin t) at the canal's. Computed once per tibia rather than
/// once per section (the trigonometry was a third of a section's cost); the values are those each section
/// computed, so the contours are the same to the bit.
pub(crate) struct ShapeTables {
    outer: Vec<(f64, f64, f64)>,
    inner: Vec<(f64, f64)>,
}

impl ShapeTables {
    /// No tables (a polygonal section needs none).
    pub(crate) fn empty() -> Self {
        ShapeTables { outer: vec![], inner: vec![] }
    }

    pub(crate) fn new(g: &TibiaGeometry) -> Self {
        super::count::add(&super::count::ANGLE_TABLES, 1);
        let angle = |i: usize, n: usize| 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        let outer = (0..g.n_outer)
            .map(|i| {
                let t = angle(i, g.n_outer);
                (t.cos(), t.sin(), (3.0 * t).cos())
            })
            .collect();
        let inner = (0..g.n_inner)
            .map(|i| {
                let t = angle(i, g.n_inner);
                (t.cos(), t.sin())
            })
            .collect();
        ShapeTables { outer, inner }
    }
}

/// The largest scale k of the ellipse c + k (a cos φ, b sin φ) whose every point is at least `wall` from
/// the boundary of the convex counter-clockwise polygon `outer` (negative if even k = 0 is too close).
///
/// Closed form, one pass over the edges (this was a bisection over sampled canal points, 190 ms per
/// tibia): inside a convex polygon the distance to the boundary is the least distance to the edges'
/// lines; for the ellipse point it is d_j − k n_j·(a cos φ, b sin φ) for edge j (outward unit normal
/// n_j, d_j the distance of c from its line), whose least value over φ is d_j − k h_j with
/// h_j = |(n_jx a, n_jy b)|, the ellipse's support function. So k = min_j (d_j − wall) / h_j, exact for
/// the ellipse; a polygon inscribed in it lies inside it and keeps at least that wall.
///
/// Per edge, with its unnormalised normal m = (dy, -dx): k_j = (m·(p_j - c) - wall |m|) / |(m_x a, m_y b)|, the
/// least of these fractions found by comparing cross products (two square roots per edge, one division).
fn canal_scale(outer: &[P2], c: P2, a: f64, b: f64, wall: f64) -> f64 {
    let n = outer.len();
    // the least fraction num / den so far (den > 0); none yet: +inf / 1
    let (mut num, mut den) = (f64::INFINITY, 1.0);
    for i in 0..n {
        let (p, q) = (outer[i], outer[if i + 1 == n { 0 } else { i + 1 }]);
        let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
        // sqrt of the squares, not hypot (a tenth of the cost): edges of metres or less cannot overflow.
        let len = (dx * dx + dy * dy).sqrt();
        if len == 0.0 {
            continue;
        }
        let k_num = dy * (p[0] - c[0]) - dx * (p[1] - c[1]) - wall * len;
        let k_den = ((dy * a) * (dy * a) + (dx * b) * (dx * b)).sqrt();
        if k_num * den < num * k_den {
            (num, den) = (k_num, k_den);
        }
    }
    num / den
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stress::geometry;

    #[test]
    fn stress_tibia_default_shape_is_valid_and_plausible() {
        let g = TibiaGeometry::default();
        g.validate().unwrap();
        let mut min_wall = f64::INFINITY;
        for i in 0..=40 {
            let z = g.length * i as f64 / 40.0;
            let s = g.section_at(z).unwrap();
            let p = s.properties();
            let wall = s.holes()[0].iter().map(|q| geometry::distance_to_ring(s.outer(), *q)).fold(f64::INFINITY, f64::min);
            let t_c = g.station_at(z).cortex;
            // the canal's vertices lie on the ellipse of canal_scale, whose wall is at least t_c exactly
            assert!(wall >= t_c * (1.0 - 1e-9) && wall < 1.2 * t_c, "wall {wall} m vs t_c {t_c} m at ζ = {z}");
            min_wall = min_wall.min(wall);
            assert!(p.area > 1.5e-4 && p.area < 6e-4, "area {} m² at {}", p.area, z);
            assert!(p.i_eta_xi.abs() < 1e-6 * p.i_eta.max(p.i_xi), "shape is symmetric about η");
        }
        assert!((1.5e-3 * (1.0 - 1e-9)..1.5e-3 * 1.01).contains(&min_wall), "thinnest wall {min_wall} m");
        // Midshaft: the AP bending stiffness (I_ξ = ∫η²) exceeds the ML one, as in real tibiae.
        let mid = g.section_at(0.5 * g.length).unwrap().properties();
        assert!(mid.i_xi > 1.3 * mid.i_eta);
        // Midshaft cortical area of the order of 300-450 mm² (adult male tibia, pQCT).
        assert!(mid.area > 3.0e-4 && mid.area < 4.5e-4, "midshaft area {}", mid.area);
        // Station interpolation reproduces the table at its nodes.
        let s = g.station_at(0.35 * g.length);
        assert!((s.ap - 0.030).abs() < 1e-12 && (s.cortex - 0.0045).abs() < 1e-12);
        let (outer, _) = g.contours(&g.station_at(0.5 * g.length));
        let ml = outer.iter().map(|p| p[1]).fold(f64::MIN, f64::max) - outer.iter().map(|p| p[1]).fold(f64::MAX, f64::min);
        let ap = outer.iter().map(|p| p[0]).fold(f64::MIN, f64::max) - outer.iter().map(|p| p[0]).fold(f64::MAX, f64::min);
        assert!((ml - 0.022).abs() < 2e-5 && (ap - 0.029).abs() < 1e-9, "extents {ap} x {ml}");
    }

    #[test]
    fn stress_tibia_canal_scale_is_the_largest_that_keeps_the_wall() {
        // Against a brute force: the wall of the scaled ellipse, sampled finely, is t_c at the scale found
        // (where the canal is not at its full size), and thinner for a 0.1 % larger canal.
        let g = TibiaGeometry::default();
        let mut scaled = 0;
        for i in 0..=20 {
            let p = g.station_at(g.length * i as f64 / 20.0);
            let (outer, _) = g.contours(&p);
            let c = [p.ap / 2.0 * p.triangularity, 0.0];
            let (ai, bi) = (p.ap / 2.0 - p.cortex, p.ml / 2.0 - p.cortex);
            let k = canal_scale(&outer, c, ai, bi, p.cortex);
            if k >= 1.0 {
                continue;
            }
            scaled += 1;
            let wall = |k: f64| {
                geometry::ellipse_ring(k * ai, k * bi, c, 0.0, 20_000)
                    .iter()
                    .map(|q| geometry::distance_to_ring(&outer, *q))
                    .fold(f64::INFINITY, f64::min)
            };
            assert!((wall(k) - p.cortex).abs() < 1e-9 * p.cortex.max(1.0) + 1e-4 * p.cortex, "{} vs {}", wall(k), p.cortex);
            assert!(wall(1.001 * k) < p.cortex);
        }
        assert!(scaled >= 10, "only {scaled} stations had a scaled canal");
    }

    #[test]
    fn stress_tibia_bad_geometry_is_error() {
        assert!(matches!(TibiaGeometry::with_length(0.0).validate(), Err(StressError::BadLength(_))));
        assert!(matches!(TibiaGeometry::with_length(-0.4).validate(), Err(StressError::BadLength(_))));
        assert!(matches!(TibiaGeometry::with_length(f64::NAN).validate(), Err(StressError::NonFinite(_))));
        assert!(matches!(TibiaGeometry::with_length(f64::INFINITY).validate(), Err(StressError::NonFinite(_))));
        let mut g = TibiaGeometry::default();
        g.stations[4].cortex = 0.012;
        assert!(matches!(g.validate(), Err(StressError::DegenerateSection(_))));
        let mut g = TibiaGeometry::default();
        g.stations[4].triangularity = 0.12; // not convex
        assert!(matches!(g.validate(), Err(StressError::BadGeometry(_))));
        let mut g = TibiaGeometry::default();
        g.stations.swap(2, 3);
        assert!(matches!(g.validate(), Err(StressError::BadGeometry(_))));
    }

    #[test]
    fn stress_tibia_contours_from_the_angle_tables_are_those_of_the_formula() {
        // the contours as each section computed them before the tables (its own trigonometry)
        let g = TibiaGeometry::default();
        for i in 0..=10 {
            let p = g.station_at(g.length * i as f64 / 10.0);
            let (outer, inner) = g.contours(&p);
            let n = g.n_outer;
            let unit: Vec<(f64, f64)> = (0..n)
                .map(|i| {
                    let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
                    let rho = 1.0 + p.triangularity * (3.0 * t).cos();
                    (rho * t.cos(), rho * t.sin())
                })
                .collect();
            let half_width = unit.iter().fold(0.0_f64, |m, u| m.max(u.1.abs()));
            let (alpha, beta) = (p.ap / 2.0, p.ml / (2.0 * half_width));
            let expected: Vec<P2> = unit.iter().map(|u| [alpha * u.0, beta * u.1]).collect();
            assert_eq!(outer, expected);
            // the canal: an ellipse_ring of the scaled semi-axes about its centre
            let centre = [alpha * p.triangularity, 0.0];
            let (ai, bi) = (p.ap / 2.0 - p.cortex, p.ml / 2.0 - p.cortex);
            let k = canal_scale(&outer, centre, ai, bi, p.cortex).clamp(0.0, 1.0);
            assert_eq!(inner, geometry::ellipse_ring(k * ai, k * bi, centre, 0.0, g.n_inner));
        }
    }
}
