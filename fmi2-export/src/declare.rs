//! Declaring an FMU's variables once: [`crate::variables!`].
//!
//! An FMU writes its value-reference struct as one declaration: each field is a variable's handle type
//! ([`crate::vr`]) and, after `=`, the variable's declaration ([`crate::Var`]: name, causality, variability,
//! start of the handle's type, unit, min/max, description, dependencies). The macro makes the struct and a
//! `declare` function that adds the fields' variables to a [`crate::TableBuilder`] in field order and returns
//! the struct of their handles: the value references, the XML (and so the GUID), the names a master sees
//! and the typed reads and writes ([`crate::Values`] by handle) all follow from that one declaration, and a
//! field cannot be left out of the table nor a variable out of the struct.
//!
//! A field is declared by anything that implements [`Declare`]: a [`crate::Var`] (one handle), an array or a
//! `Vec` of declarations (an array or `Vec` of handles, added in index order), and the explicit escape hatch
//! [`family`]: a closure given the table. A nested struct declared by the macro is a field through
//! [`family`] (`family(|t| Inner::declare(t, ..))`: the macro gives a struct its `declare`, not an
//! `impl Declare`), as is a generated family whose variables interleave (a section's five geometry
//! variables, then the next section's). Later fields may use the handles of earlier ones (an output's
//! dependencies).

use crate::table::{TableBuilder, Var};
use crate::vr::Handle;

/// A declaration of one or more variables, added to a table in a fixed order, giving back their handles.
pub trait Declare {
    /// The handle(s) the table gives back: a [`crate::vr`] handle, an array or `Vec` of them, a struct.
    type Handles;
    /// Adds the variables to `t` and returns their handles.
    fn add_to(self, t: &mut TableBuilder) -> Self::Handles;
}

impl<H: Handle> Declare for Var<H> {
    type Handles = H;
    fn add_to(self, t: &mut TableBuilder) -> H {
        t.add(self)
    }
}

/// Element 0 first (`array::map` runs in index order).
impl<D: Declare, const N: usize> Declare for [D; N] {
    type Handles = [D::Handles; N];
    fn add_to(self, t: &mut TableBuilder) -> [D::Handles; N] {
        self.map(|d| d.add_to(t))
    }
}

impl<D: Declare> Declare for Vec<D> {
    type Handles = Vec<D::Handles>;
    fn add_to(self, t: &mut TableBuilder) -> Vec<D::Handles> {
        self.into_iter().map(|d| d.add_to(t)).collect()
    }
}

/// The escape hatch of [`family`]: a closure that adds variables itself.
pub struct Family<F>(F);

/// A field declared by a closure that is given the table: for a generated family whose variables are added
/// interleaved (call a nested struct's `declare` per member), or whatever else the table needs at that
/// point. What it returns is the field.
/// ```
/// fmi2_export::variables! {
///     /// One section's variables, in table order.
///     pub struct Section(k: usize) {
///         pub zeta: fmi2_export::vr::Real = out(format!("zeta[{k}]")),
///         pub area: fmi2_export::vr::Real = out(format!("A[{k}]")),
///     }
///
///     pub struct Vrs() {
///         pub sections: Vec<Section> = fmi2_export::declare::family(|t| (1..=3).map(|k| Section::declare(t, k)).collect()),
///     }
/// }
/// fn out(name: String) -> fmi2_export::Var<fmi2_export::vr::Real> {
///     use fmi2_export::{Causality as C, Variability as V};
///     fmi2_export::Var::real(name, C::Output, V::Continuous, None, "", "")
/// }
/// let mut t = fmi2_export::TableBuilder::default();
/// let r = Vrs::declare(&mut t);
/// let names: Vec<_> = t.variables.iter().map(|v| v.name.to_string()).collect();
/// assert_eq!(names, ["zeta[1]", "A[1]", "zeta[2]", "A[2]", "zeta[3]", "A[3]"]);
/// assert_eq!((r.sections[1].zeta.vr(), r.sections[1].area.vr()), (2, 3));
/// ```
pub fn family<H, F: FnOnce(&mut TableBuilder) -> H>(f: F) -> Family<F> {
    Family(f)
}

impl<H, F: FnOnce(&mut TableBuilder) -> H> Declare for Family<F> {
    type Handles = H;
    fn add_to(self, t: &mut TableBuilder) -> H {
        (self.0)(t)
    }
}

/// Declares an FMU's variables once: structs whose fields are handles ([`crate::vr`]), each with the
/// declaration of its variable(s) after `=` ([`Declare`]: a [`crate::Var`], an array or `Vec` of them, or
/// [`family`]). For each struct it emits the struct and `fn declare(t: &mut TableBuilder, args..) -> Self`,
/// which adds the fields' variables to `t` in field order (the table's order, so the value references
/// count in it) and returns their handles. The arguments in parentheses after the struct's name are the
/// declaration's inputs (default parameters, a shared list of names); a field's declaration may use them
/// and the handles of the fields before it (by their names).
///
/// ```
/// use fmi2_export::{vr, Causality as C, Var, Variability as V};
/// fmi2_export::choice! {
///     pub enum Drive = "Drive": "Where the innervation comes from" {
///         Internal = "internal": "",
///         Inputs = "inputs": "",
///     }
/// }
/// fmi2_export::variables! {
///     /// Value references by meaning.
///     pub struct Vrs(n0: f64) {
///         pub n: [vr::Real; 2] = ["n1", "n2"].map(|name| {
///             Var::real(name, C::Input, V::Continuous, Some(n0), "1", "Innervation").range(Some(0.0), Some(1.0))
///         }),
///         pub drive: vr::Choice<Drive> = Var::choice("drive", C::Parameter, V::Fixed, Some(Drive::Internal), "Source"),
///         /// (depends on the input n[0], declared above)
///         pub n_applied: vr::Real =
///             Var::real("n1_applied", C::Output, V::Continuous, None, "1", "Innervation now").depends(&[n[0]]),
///     }
/// }
/// let mut t = fmi2_export::TableBuilder::default();
/// let r = Vrs::declare(&mut t, 0.17);
/// assert_eq!((r.n[1].vr(), r.n_applied.vr(), r.drive.vr()), (1, 2, 0));
/// assert_eq!(&t.variables[3].depends_on[..], &[0]);
/// ```
#[macro_export]
macro_rules! variables {
    ($(
        $(#[$meta:meta])*
        $vis:vis struct $name:ident ( $($arg:ident : $arg_ty:ty),* $(,)? ) {
            $( $(#[$field_meta:meta])* $field_vis:vis $field:ident : $field_ty:ty = $decl:expr ),* $(,)?
        }
    )+) => {$(
        $(#[$meta])*
        $vis struct $name {
            $( $(#[$field_meta])* $field_vis $field: $field_ty, )*
        }

        impl $name {
            /// Adds these variables to the table, in field order, and returns their handles
            /// (declared with `fmi2_export::variables!`).
            #[allow(clippy::too_many_arguments)]
            $vis fn declare(table: &mut $crate::TableBuilder, $($arg: $arg_ty),*) -> $name {
                $( let $field: $field_ty = $crate::declare::Declare::add_to($decl, table); )*
                $name { $($field),* }
            }
        }
    )+};
}

#[cfg(test)]
mod tests {
    use crate::description::{Causality as C, Variability as V};
    use crate::{vr, TableBuilder, Var};

    crate::choice! {
        enum Mode = "Mode": "" {
            Slow = "slow": "",
            Fast = "fast": "",
        }
    }

    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Foreign {
        X,
        Y,
    }

    crate::choice! {
        enum ForeignChoice for Foreign = "Foreign": "" {
            X = "x": "",
            Y = "y": "",
        }
    }

    fn out(name: String) -> Var<vr::Real> {
        Var::real(name, C::Output, V::Continuous, None, "", "")
    }

    crate::variables! {
        struct Pair(k: usize) {
            force: [vr::Real; 2] = [out(format!("F{k}_x")), out(format!("F{k}_y"))],
            site: vr::Choice<ForeignChoice> = Var::choice("site", C::Output, V::Discrete, None, ""),
        }

        struct Table(x0: f64, names: &[&'static str]) {
            x: vr::Real = Var::real("x", C::Input, V::Continuous, Some(x0), "", ""),
            mode: vr::Choice<Mode> = Var::choice("mode", C::Parameter, V::Fixed, Some(Mode::Fast), ""),
            on: vr::Boolean = Var::boolean("on", C::Parameter, V::Fixed, Some(true), ""),
            named: Vec<vr::Real> = names.iter().map(|n| out(n.to_string()).depends(&[x])).collect::<Vec<_>>(),
            grid: [[vr::Integer; 2]; 2] = std::array::from_fn(|i| {
                std::array::from_fn(|j| Var::integer(format!("g[{i},{j}]"), C::Parameter, V::Fixed, Some(0), ""))
            }),
            pairs: [Pair; 2] = crate::declare::family(|t| [1, 2].map(|k| Pair::declare(t, k))),
            side: vr::Choice<ForeignChoice> = Var::choice("side", C::Parameter, V::Fixed, Some(Foreign::Y), ""),
        }
    }

    #[test]
    fn fields_are_added_in_declaration_order_nested_ones_in_place() {
        let mut t = TableBuilder::default();
        let r = Table::declare(&mut t, 0.5, &["a", "b"]);
        let names: Vec<_> = t.variables.iter().map(|v| v.name.to_string()).collect();
        assert_eq!(
            names,
            ["x", "mode", "on", "a", "b", "g[0,0]", "g[0,1]", "g[1,0]", "g[1,1]", "F1_x", "F1_y", "site", "F2_x", "F2_y", "site", "side"]
        );
        // value references count per space in that order
        assert_eq!((r.x.vr(), r.named[1].vr(), r.pairs[0].force[1].vr(), r.pairs[1].force[0].vr()), (0, 2, 4, 5));
        assert_eq!((r.mode.vr(), r.grid[1][0].vr(), r.pairs[0].site.vr(), r.pairs[1].site.vr(), r.side.vr()), (0, 3, 5, 6, 7));
        assert_eq!(r.on.vr(), 0);
        // a later field sees an earlier one's handle; the choice type comes from the field's type
        assert_eq!(&t.variables[4].depends_on[..], &[0]);
        assert_eq!(t.enumerations.iter().map(|e| e.name).collect::<Vec<_>>(), ["Mode", "Foreign"]);
        assert_eq!(t.variables[15].start, crate::Start::Integer(2));
    }
}
