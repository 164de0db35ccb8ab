#!/usr/bin/env python3
"""Generate the equations of motion of the 8-DOF 3-D gait skeleton (chapter section 4) as Rust.

    .venv/bin/python scripts/gen_gait_eom.py                 # writes biomech/src/gait/eom_generated.rs
    .venv/bin/python scripts/gen_gait_eom.py -o /tmp/x.rs    # somewhere else (the regeneration test)

Kane's method (sympy.physics.mechanics.KanesMethod), symbolic parameters, u_i = dq_i/dt.
The kinematic chain, the frames and the sign conventions are documented in
biomech/src/gait/mod.rs (the same as those of the musculotendon geometry, gait/muscles); in short:

  N = (n1 forward, n2 left, n3 up), right-handed; the stance (right) toe is pinned at the origin.
  R1(a), R2(a): right-handed rotations by a about axis 1 (n1 = d1) and axis 2 (n2 or d2).
  Stance segment frames: foot R2(q1), shank R2(q2), thigh R2(q3) (in N, about n2);
  D = R1(q4) (pelvic list, swing side up for q4 > 0); HAT R1(q4) R2(q5), swing thigh R1(q4) R2(q6),
  swing shank R1(q4) R2(q7), swing foot R1(q4) R2(q8) (in the tilted plane, about d2).
  Each angle is that of the segment's axis s1 from the (tilted) forward horizontal, i.e. from n1 = d1:
  for the shanks, thighs and HAT s1 is the long axis pointing distally (hip->knee, knee->ankle,
  head->hips), so upright is 90 deg; for the feet s1 is the sole line heel->toe (flat foot: 0).
  s2 = n2 (stance) or d2 (HAT, swing) is the flexion axis and s3 = s1 x s2 (anterior for the long
  segments, up for a flat foot). Inertias are principal about the COM in these axes
  (ixx about s1, iyy about s2 = the sagittal axis, izz about s3).

Determinism: the script re-executes itself with PYTHONHASHSEED=0, numbers the common subexpressions
in a fixed order, and sorts parameters by name, so a rerun gives a byte-identical file
(tests/test_gait_eom_generated.py checks this).
"""
import argparse
import os
import sys
import time

if os.environ.get("PYTHONHASHSEED") != "0":
    # set and dict iteration inside SymPy (cse, Add/Mul construction) must not vary between runs
    os.environ["PYTHONHASHSEED"] = "0"
    os.execv(sys.executable, [sys.executable] + sys.argv)

import sympy as sp  # noqa: E402
from sympy.physics.mechanics import (  # noqa: E402
    KanesMethod,
    Point,
    ReferenceFrame,
    RigidBody,
    dynamicsymbols,
    inertia,
)
from sympy.printing.str import StrPrinter  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_OUT = os.path.join(ROOT, "biomech", "src", "gait", "eom_generated.rs")
NQ = 8

# ----------------------------------------------------------------------------------------------
# Symbols
# ----------------------------------------------------------------------------------------------
t = dynamicsymbols._t
q = dynamicsymbols("q1:9")
u = dynamicsymbols("u1:9")
qd = [sp.diff(qi, t) for qi in q]

PARAMS = {}  # name -> Symbol


def par(name):
    if name not in PARAMS:
        PARAMS[name] = sp.Symbol(name, real=True)
    return PARAMS[name]


g = par("g")


def seg_params(prefix, kind):
    """Mass, principal inertias about the COM and geometry of one segment."""
    d = {k: par(f"{prefix}_{k}") for k in ("m", "ixx", "iyy", "izz")}
    if kind == "foot":
        for k in ("com_x", "com_z", "heel_x", "heel_z", "toe_x", "toe_z"):
            d[k] = par(f"{prefix}_{k}")
    elif kind == "long":  # shank, thigh: length and COM distance (distal) from the proximal joint
        d["len"] = par(f"{prefix}_len")
        d["com"] = par(f"{prefix}_com")
    elif kind == "hat":  # COM and top above the hip centre, hip joint centre separation
        d["com"] = par(f"{prefix}_com")
        d["len"] = par(f"{prefix}_len")
        d["hip_width"] = par("hip_width")
    return d


SF = seg_params("st_foot", "foot")
SS = seg_params("st_shank", "long")
ST = seg_params("st_thigh", "long")
HT = seg_params("hat", "hat")
WT = seg_params("sw_thigh", "long")
WS = seg_params("sw_shank", "long")
WF = seg_params("sw_foot", "foot")

# ----------------------------------------------------------------------------------------------
# Kinematics
# ----------------------------------------------------------------------------------------------
N = ReferenceFrame("N")
F1 = N.orientnew("F1", "Axis", [q[0], N.y])
S1 = N.orientnew("S1", "Axis", [q[1], N.y])
T1 = N.orientnew("T1", "Axis", [q[2], N.y])
D = N.orientnew("D", "Axis", [q[3], N.x])
H = D.orientnew("H", "Axis", [q[4], D.y])
T2 = D.orientnew("T2", "Axis", [q[5], D.y])
S2 = D.orientnew("S2", "Axis", [q[6], D.y])
F2 = D.orientnew("F2", "Axis", [q[7], D.y])
FRAMES = [F1, S1, T1, H, T2, S2, F2]
SEGMENTS = ["ST_FOOT", "ST_SHANK", "ST_THIGH", "HAT", "SW_THIGH", "SW_SHANK", "SW_FOOT"]

# Positions from the stance toe (origin), as vectors.
r = {}
r["STANCE_TOE"] = 0 * N.x
r["STANCE_ANKLE"] = r["STANCE_TOE"] - SF["toe_x"] * F1.x - SF["toe_z"] * F1.z
r["STANCE_HEEL"] = r["STANCE_ANKLE"] + SF["heel_x"] * F1.x + SF["heel_z"] * F1.z
r["STANCE_KNEE"] = r["STANCE_ANKLE"] - SS["len"] * S1.x
r["STANCE_HIP"] = r["STANCE_KNEE"] - ST["len"] * T1.x
r["HIP_CENTRE"] = r["STANCE_HIP"] + HT["hip_width"] / 2 * D.y
r["SWING_HIP"] = r["STANCE_HIP"] + HT["hip_width"] * D.y
r["HAT_TOP"] = r["HIP_CENTRE"] - HT["len"] * H.x
r["SWING_KNEE"] = r["SWING_HIP"] + WT["len"] * T2.x
r["SWING_ANKLE"] = r["SWING_KNEE"] + WS["len"] * S2.x
r["SWING_HEEL"] = r["SWING_ANKLE"] + WF["heel_x"] * F2.x + WF["heel_z"] * F2.z
r["SWING_TOE"] = r["SWING_ANKLE"] + WF["toe_x"] * F2.x + WF["toe_z"] * F2.z
r["COM_ST_FOOT"] = r["STANCE_ANKLE"] + SF["com_x"] * F1.x + SF["com_z"] * F1.z
r["COM_ST_SHANK"] = r["STANCE_KNEE"] + SS["com"] * S1.x
r["COM_ST_THIGH"] = r["STANCE_HIP"] + ST["com"] * T1.x
r["COM_HAT"] = r["HIP_CENTRE"] - HT["com"] * H.x
r["COM_SW_THIGH"] = r["SWING_HIP"] + WT["com"] * T2.x
r["COM_SW_SHANK"] = r["SWING_KNEE"] + WS["com"] * S2.x
r["COM_SW_FOOT"] = r["SWING_ANKLE"] + WF["com_x"] * F2.x + WF["com_z"] * F2.z
POINTS = list(r.keys())
# Segment frame origins (the point that local coordinates of a segment are measured from).
ORIGINS = ["STANCE_ANKLE", "STANCE_KNEE", "STANCE_HIP", "HIP_CENTRE", "SWING_HIP", "SWING_KNEE", "SWING_ANKLE"]
COMS = ["COM_ST_FOOT", "COM_ST_SHANK", "COM_ST_THIGH", "COM_HAT", "COM_SW_THIGH", "COM_SW_SHANK", "COM_SW_FOOT"]
SEGP = [SF, SS, ST, HT, WT, WS, WF]


def ncomp(v):
    return [v.dot(N.x), v.dot(N.y), v.dot(N.z)]


qd_to_u = dict(zip(qd, u))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-o", "--out", default=DEFAULT_OUT)
    args = ap.parse_args()
    t0 = time.time()

    O = Point("O")
    O.set_vel(N, 0)
    bodies = []
    loads = []
    for name, frame, com, sp_ in zip(SEGMENTS, FRAMES, COMS, SEGP):
        P = O.locatenew(com, r[com])
        P.set_vel(N, r[com].dt(N).subs(qd_to_u))
        I = inertia(frame, sp_["ixx"], sp_["iyy"], sp_["izz"])
        bodies.append(RigidBody(name, P, frame, sp_["m"], (I, P)))
        loads.append((P, -sp_["m"] * g * N.z))

    kd = [qd[i] - u[i] for i in range(NQ)]
    kane = KanesMethod(N, q_ind=list(q), u_ind=list(u), kd_eqs=kd)
    kane.kanes_equations(bodies, loads)
    MM = kane.mass_matrix
    FF = kane.forcing
    print(f"Kane's equations: {time.time() - t0:.1f} s", file=sys.stderr)

    KE = sum(b.kinetic_energy(N) for b in bodies).subs(qd_to_u)
    PE = sum(b.mass * g * b.masscenter.pos_from(O).dot(N.z) for b in bodies)

    pos = {k: ncomp(r[k]) for k in POINTS}
    jac = {k: [[sp.diff(c, q[j]) for j in range(NQ)] for c in pos[k]] for k in POINTS}
    # dJ/dt u: the velocity-product part of a point's acceleration, a = J du/dt + (dJ/dt) u
    bias = {k: [sum(sp.diff(jac[k][i][j], q[m]) * u[m] * u[j] for j in range(NQ) for m in range(NQ))
                for i in range(3)] for k in POINTS}
    rot = [N.dcm(fr) for fr in FRAMES]  # columns: the segment's b1, b2, b3 in N components
    angw = []
    for fr in FRAMES:
        w = ncomp(fr.ang_vel_in(N))
        angw.append([[sp.diff(c, qd[j]) for j in range(NQ)] for c in w])
    # sole angle of the swing foot with the ground (positive: toe above heel, about -q8), gradient
    delta = sp.asin(F2.x.dot(N.z))
    ddelta = [sp.diff(delta, q[j]) for j in range(NQ)]
    print(f"kinematics: {time.time() - t0:.1f} s", file=sys.stderr)

    out = emit(MM, FF, KE, PE, pos, jac, bias, rot, angw, delta, ddelta)
    with open(args.out, "w") as f:
        f.write(out)
    print(f"wrote {args.out} ({len(out)} bytes) in {time.time() - t0:.1f} s", file=sys.stderr)


# ----------------------------------------------------------------------------------------------
# Rust printing
# ----------------------------------------------------------------------------------------------
class F64Printer(StrPrinter):
    """Rust f64 expressions on top of SymPy's string printer (its precedence rules).

    Not SymPy's RustCodePrinter: in SymPy 1.14 it prints a*(-b*c - d*e) as `a*-b*c - d*e`.
    Every number is an f64 literal, integer powers are `powi(i32)`, functions are methods."""

    def _print_Integer(self, expr):
        return f"{int(expr)}.0"

    def _print_Rational(self, expr):
        return f"({int(expr.p)}.0/{int(expr.q)}.0)"

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Pow(self, expr, rational=False):
        b, e = expr.base, expr.exp
        base = self._print(b) if b.is_Symbol else f"({self._print(b)})"
        if e.is_Integer:
            n = int(e)
            if n == -1:
                return f"{base}.recip()"
            return f"{base}.powi({n})"
        if e == sp.Rational(1, 2):
            return f"{base}.sqrt()"
        if e == -sp.Rational(1, 2):
            return f"{base}.sqrt().recip()"
        raise ValueError(f"unexpected power {expr}")

    def _print_Function(self, expr):
        names = {"asin": "asin", "acos": "acos", "atan": "atan", "sin": "sin", "cos": "cos", "exp": "exp"}
        name = type(expr).__name__
        if name not in names or len(expr.args) != 1:
            raise ValueError(f"no Rust form for {expr}")
        a = expr.args[0]
        arg = self._print(a) if a.is_Symbol else f"({self._print(a)})"
        return f"{arg}.{names[name]}()"

    _print_asin = _print_acos = _print_atan = _print_sin = _print_cos = _print_exp = _print_Function


PRINTER = F64Printer()

QS = [sp.Symbol(f"q{i + 1}", real=True) for i in range(NQ)]
US = [sp.Symbol(f"u{i + 1}", real=True) for i in range(NQ)]
SS_ = [sp.Symbol(f"s{i + 1}", real=True) for i in range(NQ)]
CS_ = [sp.Symbol(f"c{i + 1}", real=True) for i in range(NQ)]


def plain(e):
    """Dynamic symbols -> plain q_i, u_i; sin(q_i), cos(q_i) -> s_i, c_i."""
    e = sp.sympify(e)
    e = e.subs(dict(zip(qd, US))).subs(dict(zip(u, US))).subs(dict(zip(q, QS)))
    trig = {}
    for i in range(NQ):
        trig[sp.sin(QS[i])] = SS_[i]
        trig[sp.cos(QS[i])] = CS_[i]
    e = e.xreplace(trig)
    return e


def body(exprs, shapes_out, keep=None):
    """cse over a flat list of expressions; returns (q prelude, trig prelude, rest, printed outputs,
    trig-used indices).

    `keep`: indices of the outputs to return; the cse still runs over all of `exprs` and only the
    subexpressions the kept outputs need are printed, so they are computed exactly as in the
    function returning all of them (the same bits).

    Two preludes for the same body: `q` computes the sin/cos pairs it needs from q itself,
    `trig` reads them from a `Trig` computed once by the caller (`t`)."""
    flat = [plain(e) for e in exprs]
    reps, red = sp.cse(flat, symbols=sp.numbered_symbols("x", real=True), order="canonical")
    if keep is not None:
        red = [red[i] for i in keep]
        need = set().union(*(v.free_symbols for v in red))
        kept = []
        for s, v in reversed(reps):
            if s in need:
                kept.append((s, v))
                need |= v.free_symbols
        reps = kept[::-1]
    used = set()
    for _, v in reps:
        used |= v.free_symbols
    for v in red:
        used |= v.free_symbols
    qlines, tlines, lines, trig_used = [], [], [], []
    for i in range(NQ):
        if QS[i] in used:
            raise ValueError(f"q{i + 1} outside sin/cos: the Trig form cannot express it")
        if SS_[i] in used or CS_[i] in used:
            trig_used.append(i)
            qlines.append(f"    let (s{i + 1}, c{i + 1}) = q[{i}].sin_cos();")
            if SS_[i] in used:
                tlines.append(f"    let s{i + 1} = t.s[{i}];")
            if CS_[i] in used:
                tlines.append(f"    let c{i + 1} = t.c[{i}];")
    for i in range(NQ):
        if US[i] in used:
            lines.append(f"    let u{i + 1} = u[{i}];")
    for name in sorted(PARAMS):
        if PARAMS[name] in used:
            lines.append(f"    let {name} = p.{name};")
    for s, v in reps:
        lines.append(f"    let {s} = {PRINTER.doprint(v)};")
    return qlines, tlines, lines, [PRINTER.doprint(v) for v in red], trig_used


def nest(vals, shape):
    """Rust array literal of a flat list in row-major order over `shape`."""
    if len(shape) == 1:
        assert len(vals) == shape[0]
        return "[" + ", ".join(vals) + "]"
    n = len(vals) // shape[0]
    return "[" + ",\n        ".join(nest(vals[i * n:(i + 1) * n], shape[1:]) for i in range(shape[0])) + "]"


def rs_fn(doc, sig, ret, exprs, shape, keep=None):
    """`name(args)` from q, and `name_trig(args with t: &Trig for q)` from precomputed sin/cos.

    The two share one cse body, so they return the same bits. When the body needs every sin/cos
    pair, `name` just calls `name_trig(.., &trig(q), ..)`; otherwise (a few angles) it keeps its
    own, cheaper prelude."""
    name, args = sig[:sig.index("(")], sig[sig.index("(") + 1:-1].split(", ")
    qlines, tlines, lines, outs, trig_used = body(exprs, shape, keep)
    if shape == ():
        val = outs[0]
    elif shape == "scalar+vec":
        val = f"({outs[0]}, [{', '.join(outs[1:])}])"
    else:
        val = nest(outs, shape)
    targs = [a.replace("q: &[f64; 8]", "t: &Trig") for a in args]
    docs = [f"/// {d}" for d in doc.split("\n")]
    src = docs + ["#[rustfmt::skip]", f"pub fn {name}({', '.join(args)}) -> {ret} {{"]
    if len(trig_used) == NQ:
        call = [a.split(":")[0] for a in args]
        call = ["&trig(q)" if a == "q" else a for a in call]
        src += [f"    {name}_trig({', '.join(call)})", "}", ""]
    else:
        src += qlines + lines + [f"    {val}", "}", ""]
    src += [f"/// As [`{name}`], with the sines and cosines of q from [`trig`].", "#[rustfmt::skip]",
            f"pub fn {name}_trig({', '.join(targs)}) -> {ret} {{"] + tlines + lines + [f"    {val}", "}", ""]
    return "\n".join(src)


def emit(MM, FF, KE, PE, pos, jac, bias, rot, angw, delta, ddelta):
    P = "p: &EomParams, q: &[f64; 8]"
    PU = P + ", u: &[f64; 8]"
    out = [
        "// @generated by scripts/gen_gait_eom.py -- do not edit by hand.",
        "// Regenerate: .venv/bin/python scripts/gen_gait_eom.py  (SymPy " + sp.__version__ + ", Kane's method);",
        "// tests/test_gait_eom_generated.py checks that a rerun reproduces this file byte for byte.",
        "//! Equations of motion of the 8-DOF gait skeleton, generated: M(q) du/dt = forcing(q, u) + Q_ext,",
        "//! u = dq/dt. Frames, angles and points are documented in `gait/mod.rs` and the generator.",
        "#![allow(clippy::all, unused_variables, unused_parens, non_snake_case, clippy::excessive_precision)]",
        "",
        "/// Number of generalized coordinates.",
        "pub const NQ: usize = 8;",
        "",
        "/// Symbolic parameters of the generated equations (SI units; see `gait/skeleton/segments.rs`).",
        "#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]",
        "pub struct EomParams {",
    ]
    out += [f"    pub {n}: f64," for n in sorted(PARAMS)]
    out += ["}", ""]
    out += ["/// Indices into `point_positions` / `point_jacobians` / `point_accel_bias`."]
    for i, k in enumerate(POINTS):
        out.append(f"pub const {k}: usize = {i};")
    out.append(f"pub const N_POINTS: usize = {len(POINTS)};")
    out.append("/// Point names, in index order.")
    out.append("pub const POINT_NAMES: [&str; N_POINTS] = [" + ", ".join(f'"{k.lower()}"' for k in POINTS) + "];")
    out += ["", "/// Segment indices into `segment_rotations` / `segment_angular_jacobians`."]
    for i, k in enumerate(SEGMENTS):
        out.append(f"pub const {k}: usize = {i};")
    out.append(f"pub const N_SEGMENTS: usize = {len(SEGMENTS)};")
    out.append("/// Origin point (index) of each segment's frame, and its centre of mass.")
    out.append("pub const SEGMENT_ORIGIN: [usize; N_SEGMENTS] = [" + ", ".join(ORIGINS) + "];")
    out.append("pub const SEGMENT_COM: [usize; N_SEGMENTS] = [" + ", ".join(COMS) + "];")
    out += [
        "",
        "/// Sines and cosines of the generalized coordinates, `s[i] = sin q_(i+1)`, `c[i] = cos q_(i+1)`:",
        "/// computed once per right-hand side by [`trig`] and shared by the `*_trig` functions.",
        "#[derive(Debug, Clone, Copy, PartialEq)]",
        "pub struct Trig {",
        "    pub s: [f64; 8],",
        "    pub c: [f64; 8],",
        "}",
        "",
        "/// The sines and cosines of q (`f64::sin_cos`, as the q-taking functions use).",
        "#[inline]",
        "pub fn trig(q: &[f64; 8]) -> Trig {",
        "    let mut t = Trig { s: [0.0; 8], c: [0.0; 8] };",
        "    for i in 0..8 {",
        "        let (s, c) = q[i].sin_cos();",
        "        t.s[i] = s;",
        "        t.c[i] = c;",
        "    }",
        "    t",
        "}",
        "",
    ]

    out.append(rs_fn("Mass matrix M(q) (symmetric positive definite).", f"mass_matrix({P})", "[[f64; 8]; 8]",
                     [MM[i, j] for i in range(NQ) for j in range(NQ)], (NQ, NQ)))
    out.append(rs_fn("Forcing: gravity and the Coriolis/centrifugal terms, M du/dt = forcing + Q_ext.",
                     f"forcing({PU})", "[f64; 8]", [FF[i] for i in range(NQ)], (NQ,)))
    out.append(rs_fn("Kinetic energy (J).", f"kinetic_energy({PU})", "f64", [KE], ()))
    out.append(rs_fn("Potential energy of gravity (J), zero at the height of the stance toe.",
                     f"potential_energy({P})", "f64", [PE], ()))
    out.append(rs_fn("Positions of the named points in N components (m), from the stance toe.",
                     f"point_positions({P})", "[[f64; 3]; N_POINTS]",
                     [c for k in POINTS for c in pos[k]], (len(POINTS), 3)))
    out.append(rs_fn("Heights (n3) of the stance and swing heels (m): the contact's part of `point_positions`,\n"
                     "computed as there (the same bits) without the other points.",
                     f"heel_heights({P})", "[f64; 2]", [c for k in POINTS for c in pos[k]], (2,),
                     keep=[3 * POINTS.index("STANCE_HEEL") + 2, 3 * POINTS.index("SWING_HEEL") + 2]))
    out.append(rs_fn("Jacobians J[k][i][j] = d r_k,i / d q_j of the named points (velocity = J u).",
                     f"point_jacobians({P})", "[[[f64; 8]; 3]; N_POINTS]",
                     [jac[k][i][j] for k in POINTS for i in range(3) for j in range(NQ)], (len(POINTS), 3, NQ)))
    out.append(rs_fn("(dJ/dt) u of the named points: acceleration = J du/dt + this.",
                     f"point_accel_bias({PU})", "[[f64; 3]; N_POINTS]",
                     [bias[k][i] for k in POINTS for i in range(3)], (len(POINTS), 3)))
    out.append(rs_fn("Rotation matrices N <- segment: column c is the segment's unit vector b_(c+1) in N.",
                     "segment_rotations(q: &[f64; 8])", "[[[f64; 3]; 3]; N_SEGMENTS]",
                     [R[i, j] for R in rot for i in range(3) for j in range(3)], (len(rot), 3, 3)))
    out.append(rs_fn("Angular-velocity Jacobians W[s][i][j]: omega_s (N components) = W[s] u.",
                     "segment_angular_jacobians(q: &[f64; 8])", "[[[f64; 8]; 3]; N_SEGMENTS]",
                     [w[i][j] for w in angw for i in range(3) for j in range(NQ)], (len(angw), 3, NQ)))
    out.append(rs_fn("Angle of the swing foot's sole line with the ground (rad, toe up positive) and its gradient.",
                     "swing_sole_angle(q: &[f64; 8])", "(f64, [f64; 8])",
                     [delta] + ddelta, "scalar+vec"))
    return "\n".join(out)


if __name__ == "__main__":
    main()
