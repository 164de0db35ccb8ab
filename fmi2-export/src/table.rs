//! Building a variable table: typed declarations ([`Var`]) added in table order ([`TableBuilder`]), each
//! giving back the handle of its type ([`crate::vr`]) with the value reference the table assigns.

use crate::choice::Choice;
use crate::description::{Causality, Enumeration, Text, Type, Variability, Variable};
use crate::vr::{self, Handle};
use std::borrow::Cow;

/// One variable's declaration, typed by the handle it gives when added: `Var<vr::Real>` from
/// [`Var::real`], and so on. Its start value is of the variable's type (a choice's is an item).
#[derive(Clone, Debug)]
pub struct Var<H> {
    variable: Variable,
    /// The handle, without its value reference yet.
    handle: H,
    /// A choice's enumeration type, for the table's list.
    enumeration: Option<Enumeration>,
}

impl Var<vr::Real> {
    /// A Real variable; `start` is required for inputs and parameters, absent otherwise.
    pub fn real(
        name: impl Into<Text>,
        causality: Causality,
        variability: Variability,
        start: Option<f64>,
        unit: &'static str,
        description: impl Into<Text>,
    ) -> Self {
        Var { variable: Variable::real(name, causality, variability, start, unit, description), handle: vr::Real::UNSET, enumeration: None }
    }

    pub fn range(mut self, min: Option<f64>, max: Option<f64>) -> Self {
        self.variable = self.variable.range(min, max);
        self
    }

    /// The Real inputs this output depends on directly (copied into the table).
    pub fn depends(mut self, on: &[vr::Real]) -> Self {
        self.variable.depends_on = Cow::Owned(on.iter().map(|h| h.vr()).collect());
        self
    }
}

impl Var<vr::Integer> {
    pub fn integer(
        name: impl Into<Text>,
        causality: Causality,
        variability: Variability,
        start: Option<i32>,
        description: impl Into<Text>,
    ) -> Self {
        Var { variable: Variable::integer(name, causality, variability, start, description), handle: vr::Integer::UNSET, enumeration: None }
    }

    pub fn range(mut self, min: Option<f64>, max: Option<f64>) -> Self {
        self.variable = self.variable.range(min, max);
        self
    }
}

impl Var<vr::Boolean> {
    pub fn boolean(
        name: impl Into<Text>,
        causality: Causality,
        variability: Variability,
        start: Option<bool>,
        description: impl Into<Text>,
    ) -> Self {
        Var { variable: Variable::boolean(name, causality, variability, start, description), handle: vr::Boolean::UNSET, enumeration: None }
    }
}

/// Where [`Var::choice`] lives: its handle type is given by the choice type, `Var::choice::<E>(..)`, which an
/// impl of `Var<vr::Choice<E>>` could not be called with.
impl Var<()> {
    /// An enumeration variable of the choice type `E` (an Integer in the XML, its items in the description:
    /// see [`crate::xml`]). The name is a literal: the handle holds it for the message of a value that is no
    /// item ([`crate::Values::choice`]).
    pub fn choice<E: Choice>(
        name: &'static str,
        causality: Causality,
        variability: Variability,
        start: Option<E::Item>,
        description: impl Into<Text>,
    ) -> Var<vr::Choice<E>> {
        // The enumeration's index in the table is set when the variable is added.
        let variable = Variable::enumeration(name, 0, causality, variability, start.map(E::value), description);
        Var { variable, handle: vr::Choice::named(name), enumeration: Some(E::ENUMERATION) }
    }
}

impl<H: Handle> Var<H> {
    /// The Real inputs this output depends on directly, as value references: one list shared by many
    /// outputs (the XML writes a list the previous output had once; TibiaStress's 1,628 outputs share one).
    pub fn depends_on_static(mut self, on: &'static [u32]) -> Self {
        self.variable.depends_on = Cow::Borrowed(on);
        self
    }

    /// The declared variable (its value reference is set when it is added).
    pub fn variable(&self) -> &Variable {
        &self.variable
    }
}

/// Builds a variable table with value references assigned densely, in order, per space, and the list of
/// enumeration types its choices use, in the order of first use.
#[derive(Default)]
pub struct TableBuilder {
    pub variables: Vec<Variable>,
    pub enumerations: Vec<Enumeration>,
    next: [u32; 3],
}

impl TableBuilder {
    /// Adds `v` and returns its handle.
    pub fn add<H: Handle>(&mut self, v: Var<H>) -> H {
        let Var { mut variable, handle, enumeration } = v;
        if let Some(e) = enumeration {
            // One entry per enumeration type (a type is known by its name and its items).
            let k = match self.enumerations.iter().position(|x| x.name == e.name && x.items == e.items) {
                Some(k) => k,
                None => {
                    self.enumerations.push(e);
                    self.enumerations.len() - 1
                }
            };
            variable.ty = Type::Enumeration(k);
        }
        let k = variable.space() as usize;
        let vr = self.next[k];
        variable.vr = vr;
        self.next[k] += 1;
        self.variables.push(variable);
        handle.with_vr(vr)
    }
}

#[cfg(test)]
mod tests {
    use super::{TableBuilder, Var};
    use crate::description::{Causality as C, Start, Type, Variability as V};
    use crate::{Choice, Failure, Values};

    /// A model description holding the builder's table.
    fn description(t: TableBuilder) -> crate::Description {
        crate::Description {
            model_name: "T",
            model_identifier: "T",
            description: "",
            author: "",
            version: "",
            default_experiment: crate::DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-6, step_size: 1e-3 },
            capabilities: crate::Capabilities::NONE,
            enumerations: t.enumerations,
            variables: t.variables,
            guid_cache: Default::default(),
        }
    }

    crate::choice! {
        enum Mode = "Mode": "How" {
            Slow = "slow": "",
            Fast = "fast": "",
        }
    }

    crate::choice! {
        enum Level = "Level": "" {
            Low = "low": "",
            Mid = "mid": "",
            High = "high": "",
        }
    }

    #[test]
    fn handles_count_densely_per_space_in_table_order() {
        let mut t = TableBuilder::default();
        let x = t.add(Var::real("x", C::Parameter, V::Fixed, Some(1.5), "", "").range(Some(0.0), None));
        let mode = t.add(Var::choice::<Mode>("mode", C::Parameter, V::Fixed, Some(Mode::Fast), ""));
        let n = t.add(Var::integer("n", C::Parameter, V::Fixed, Some(3), ""));
        let on = t.add(Var::boolean("on", C::Parameter, V::Fixed, Some(true), ""));
        let y = t.add(Var::real("y", C::Output, V::Continuous, None, "", "").depends(&[x]));
        let level = t.add(Var::choice::<Level>("level", C::Output, V::Discrete, None, ""));
        let mode2 = t.add(Var::choice::<Mode>("mode2", C::Output, V::Discrete, None, ""));
        assert_eq!((x.vr(), y.vr()), (0, 1));
        assert_eq!((mode.vr(), n.vr(), level.vr(), mode2.vr()), (0, 1, 2, 3));
        assert_eq!(on.vr(), 0);
        assert_eq!(mode.name(), "mode");
        // one entry per enumeration type, in the order of first use
        assert_eq!(t.enumerations.iter().map(|e| e.name).collect::<Vec<_>>(), ["Mode", "Level"]);
        let ty = |name: &str| t.variables.iter().find(|v| v.name == name).unwrap().ty;
        assert_eq!(
            (ty("mode"), ty("level"), ty("mode2"), ty("n")),
            (Type::Enumeration(0), Type::Enumeration(1), Type::Enumeration(0), Type::Integer)
        );
        // a choice's start is its item's value
        assert_eq!(t.variables[1].start, Start::Integer(2));
        assert_eq!(&t.variables[4].depends_on[..], &[0]);
    }

    #[test]
    fn values_are_read_and_written_by_type() {
        let mut t = TableBuilder::default();
        let x = t.add(Var::real("x", C::Parameter, V::Fixed, Some(1.5), "", ""));
        let mode = t.add(Var::choice::<Mode>("mode", C::Parameter, V::Fixed, Some(Mode::Fast), ""));
        let n = t.add(Var::integer("n", C::Parameter, V::Fixed, Some(3), ""));
        let on = t.add(Var::boolean("on", C::Parameter, V::Fixed, Some(true), ""));
        let level = t.add(Var::choice::<Level>("level", C::Output, V::Discrete, None, ""));
        let d = description(t);
        d.validate().unwrap();
        let mut v = Values::from_start(&d);
        assert_eq!((v[x], v[n], v[on]), (1.5, 3, true));
        assert_eq!(v.choice(mode), Ok(Mode::Fast));
        v[x] = 2.0;
        v[n] = 4;
        v[on] = false;
        v.set_choice(level, Level::High);
        assert_eq!((v.reals[0], v.integers[1], v.booleans[0], v.integers[2]), (2.0, 4, false, 3));
        assert_eq!(v.choice(level), Ok(Level::High));
        // a value that is no item: an error naming the variable and the items, not a panic
        for bad in [0, 3, -7] {
            v.integers[mode.vr() as usize] = bad;
            assert_eq!(v.choice(mode), Err(Failure::Error(format!("mode = {bad} is not an item of Mode (1=slow, 2=fast)"))));
            assert_eq!(v.choice_value(mode), bad);
        }
        assert_eq!(Mode::value(Mode::Slow), 1);
    }

    #[test]
    fn two_enumeration_types_of_one_name_are_refused() {
        crate::choice! {
            enum OtherMode = "Mode": "How" {
                Only = "only": "",
            }
        }
        let mut t = TableBuilder::default();
        t.add(Var::choice::<Mode>("a", C::Parameter, V::Fixed, Some(Mode::Slow), ""));
        t.add(Var::choice::<OtherMode>("b", C::Parameter, V::Fixed, Some(OtherMode::Only), ""));
        assert_eq!(t.enumerations.len(), 2);
        let d = description(t);
        assert_eq!(d.validate(), Err("enumeration type 'Mode' appears twice".to_string()));
    }
}
