//! Plane polygon geometry in section coordinates `[η, ξ]` (metres).
//!
//! Everything the section properties need is done with closed polygons ("rings"):
//! exact area integrals by the shoelace/Green's-theorem formulas, a half-plane clip, line/ring
//! intersections. All of it is hand-written (about a hundred lines) rather than pulled from a
//! geometry crate: we need only convex half-plane clipping of simple rings, the formulas are
//! textbook, and keeping them here lets the tests check them against closed forms directly.

/// A point `[η, ξ]` of a cross-section, in metres.
pub type P2 = [f64; 2];

/// Area integrals of a region: `a = ∫dA`, `s_eta = ∫η dA`, `s_xi = ∫ξ dA`,
/// `ee = ∫η² dA`, `xx = ∫ξ² dA`, `ex = ∫ηξ dA`, all about the coordinate origin.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RawMoments {
    pub a: f64,
    pub s_eta: f64,
    pub s_xi: f64,
    pub ee: f64,
    pub xx: f64,
    pub ex: f64,
}

impl RawMoments {
    pub fn minus(self, o: RawMoments) -> RawMoments {
        RawMoments {
            a: self.a - o.a,
            s_eta: self.s_eta - o.s_eta,
            s_xi: self.s_xi - o.s_xi,
            ee: self.ee - o.ee,
            xx: self.xx - o.xx,
            ex: self.ex - o.ex,
        }
    }
}

/// Signed area integrals of a closed ring (positive when counter-clockwise in the (η, ξ) plane).
///
/// Green's theorem on each edge gives the exact integrals of a polygon; because they are signed,
/// zero-width "bridge" edges that a Sutherland–Hodgman clip of a non-convex ring may create
/// contribute nothing, so clipped rings can be fed straight in.
pub fn ring_moments(ring: &[P2]) -> RawMoments {
    let n = ring.len();
    let mut m = RawMoments::default();
    if n < 3 {
        return m;
    }
    for i in 0..n {
        let [x0, y0] = ring[i];
        let [x1, y1] = ring[(i + 1) % n];
        let c = x0 * y1 - x1 * y0;
        m.a += c;
        m.s_eta += (x0 + x1) * c;
        m.s_xi += (y0 + y1) * c;
        m.ee += (x0 * x0 + x0 * x1 + x1 * x1) * c;
        m.xx += (y0 * y0 + y0 * y1 + y1 * y1) * c;
        m.ex += (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) * c;
    }
    m.a /= 2.0;
    m.s_eta /= 6.0;
    m.s_xi /= 6.0;
    m.ee /= 12.0;
    m.xx /= 12.0;
    m.ex /= 24.0;
    m
}

/// Reorients a ring counter-clockwise (positive signed area).
pub fn make_ccw(mut ring: Vec<P2>) -> Vec<P2> {
    if ring_moments(&ring).a < 0.0 {
        ring.reverse();
    }
    ring
}

/// Sutherland–Hodgman clip of a ring to the half-plane `n · p >= c`.
///
/// Hand-written: one convex clipping edge is the simplest case of the algorithm (~30 lines), and it is
/// exact for our use, since only the signed area integrals of the result are used (see
/// [`ring_moments`]); a general polygon-boolean crate would be a heavy dependency for this.
pub fn clip_half_plane(ring: &[P2], n: P2, c: f64) -> Vec<P2> {
    let side = |p: P2| n[0] * p[0] + n[1] * p[1] - c;
    let len = ring.len();
    let mut out = Vec::with_capacity(len + 4);
    if len < 3 {
        return out;
    }
    for i in 0..len {
        let cur = ring[i];
        let prev = ring[(i + len - 1) % len];
        let (dc, dp) = (side(cur), side(prev));
        let cur_in = dc >= 0.0;
        let prev_in = dp >= 0.0;
        if cur_in != prev_in {
            // Edge crosses the clip line: add the crossing point. dp != dc here.
            let t = dp / (dp - dc);
            out.push([prev[0] + t * (cur[0] - prev[0]), prev[1] + t * (cur[1] - prev[1])]);
        }
        if cur_in {
            out.push(cur);
        }
    }
    if out.len() < 3 {
        out.clear();
    }
    out
}

/// Parameters `t` where the line `p + t d` crosses the edges of `ring` (half-open edge rule, so a
/// line through a vertex counts it once).
fn line_crossings(ring: &[P2], p: P2, d: P2, out: &mut Vec<f64>) {
    // Work in a frame where the line is the u axis: v = cross(d, q - p).
    let len = ring.len();
    let dd = d[0] * d[0] + d[1] * d[1];
    for i in 0..len {
        let a = ring[i];
        let b = ring[(i + 1) % len];
        let va = d[0] * (a[1] - p[1]) - d[1] * (a[0] - p[0]);
        let vb = d[0] * (b[1] - p[1]) - d[1] * (b[0] - p[0]);
        if (va > 0.0) != (vb > 0.0) {
            let s = va / (va - vb);
            let q = [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
            out.push(((q[0] - p[0]) * d[0] + (q[1] - p[1]) * d[1]) / dd);
        }
    }
}

/// Length of the line through `p` with direction `d` (any length) that lies inside the region
/// bounded by `rings` (outer contour and holes, even-odd rule), in the units of `p`.
pub fn material_length(rings: &[&[P2]], p: P2, d: P2) -> f64 {
    let mut ts = Vec::new();
    for r in rings {
        line_crossings(r, p, d, &mut ts);
    }
    ts.sort_by(|a, b| a.total_cmp(b));
    let dn = (d[0] * d[0] + d[1] * d[1]).sqrt();
    ts.chunks_exact(2).map(|w| (w[1] - w[0]) * dn).sum()
}

/// Largest `t > 0` at which the ray `o + t d` crosses `ring` (the exit from an outer contour).
pub fn ray_exit(ring: &[P2], o: P2, d: P2) -> Option<f64> {
    let mut ts = Vec::new();
    line_crossings(ring, o, d, &mut ts);
    ts.into_iter().filter(|t| *t > 0.0).max_by(|a, b| a.total_cmp(b))
}

/// Even-odd point-in-ring test.
pub fn point_in_ring(ring: &[P2], p: P2) -> bool {
    let mut ts = Vec::new();
    line_crossings(ring, p, [1.0, 0.0], &mut ts);
    ts.iter().filter(|t| **t > 0.0).count() % 2 == 1
}

/// Shortest distance from `p` to the edges of `ring`.
pub fn distance_to_ring(ring: &[P2], p: P2) -> f64 {
    let len = ring.len();
    let mut best = f64::INFINITY;
    for i in 0..len {
        let a = ring[i];
        let b = ring[(i + 1) % len];
        let ab = [b[0] - a[0], b[1] - a[1]];
        let ap = [p[0] - a[0], p[1] - a[1]];
        let l2 = ab[0] * ab[0] + ab[1] * ab[1];
        let s = if l2 > 0.0 { ((ap[0] * ab[0] + ap[1] * ab[1]) / l2).clamp(0.0, 1.0) } else { 0.0 };
        let q = [a[0] + s * ab[0] - p[0], a[1] + s * ab[1] - p[1]];
        best = best.min((q[0] * q[0] + q[1] * q[1]).sqrt());
    }
    best
}

/// `n` vertices of the ellipse with semi-axes `a` (along η) and `b` (along ξ), centre `c`,
/// rotated by `rot` radians (counter-clockwise from η towards ξ).
///
/// The vertices lie ON the ellipse, so the inscribed polygon is slightly smaller than the ellipse
/// (relative area error about (2π²/3)/n²); tests use n large enough for their tolerances.
pub fn ellipse_ring(a: f64, b: f64, c: P2, rot: f64, n: usize) -> Vec<P2> {
    let (sr, cr) = rot.sin_cos();
    (0..n)
        .map(|i| {
            let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            let (u, v) = (a * t.cos(), b * t.sin());
            [c[0] + cr * u - sr * v, c[1] + sr * u + cr * v]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<P2> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    }

    #[test]
    fn stress_geometry_rectangle_moments_exact() {
        let r = rect(1.0, 2.0, 4.0, 3.0); // 3 x 1
        let m = ring_moments(&r);
        assert!((m.a - 3.0).abs() < 1e-12);
        assert!((m.s_eta - 3.0 * 2.5).abs() < 1e-12);
        assert!((m.s_xi - 3.0 * 2.5).abs() < 1e-12);
        // ∫η² over [1,4]x[2,3] = (64-1)/3 ; ∫ξ² = 3 (27-8)/3 ; ∫ηξ = (16-1)/2 (9-4)/2
        assert!((m.ee - 21.0).abs() < 1e-12);
        assert!((m.xx - 19.0).abs() < 1e-12);
        assert!((m.ex - 18.75).abs() < 1e-12);
        let cw: Vec<P2> = r.iter().rev().copied().collect();
        assert!((ring_moments(&cw).a + 3.0).abs() < 1e-12);
        assert!((ring_moments(&make_ccw(cw)).a - 3.0).abs() < 1e-12);
    }

    #[test]
    fn stress_geometry_clip_and_lines() {
        let r = rect(0.0, 0.0, 2.0, 1.0);
        let half = clip_half_plane(&r, [1.0, 0.0], 0.5); // keep η >= 0.5
        assert!((ring_moments(&half).a - 1.5).abs() < 1e-12);
        let diag = clip_half_plane(&r, [1.0, 1.0], 2.0); // triangle above η + ξ = 2
        assert!((ring_moments(&diag).a - 0.5).abs() < 1e-12);
        assert!(clip_half_plane(&r, [1.0, 0.0], 5.0).is_empty());
        // A concave U shape clipped across both arms keeps both arms (bridge edges cancel).
        let u = vec![[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [2.0, 3.0], [2.0, 1.0], [1.0, 1.0], [1.0, 3.0], [0.0, 3.0]];
        let top = clip_half_plane(&u, [0.0, 1.0], 2.0);
        assert!((ring_moments(&top).a - 2.0).abs() < 1e-12);
        let hole = rect(0.5, 0.25, 1.5, 0.75);
        let rings: [&[P2]; 2] = [&r, &hole];
        assert!((material_length(&rings, [0.0, 0.5], [1.0, 0.0]) - 1.0).abs() < 1e-12);
        assert!((material_length(&rings, [0.0, 0.1], [3.0, 0.0]) - 2.0).abs() < 1e-12);
        assert!((ray_exit(&r, [1.0, 0.5], [0.0, 1.0]).unwrap() - 0.5).abs() < 1e-12);
        assert!(point_in_ring(&r, [1.0, 0.5]) && !point_in_ring(&r, [3.0, 0.5]));
        assert!((distance_to_ring(&r, [3.0, 0.5]) - 1.0).abs() < 1e-12);
    }
}
