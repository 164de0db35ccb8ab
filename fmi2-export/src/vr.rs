//! Value-reference handles by type, and the model's typed reads and writes of its [`Values`] with them.
//!
//! The table builder ([`crate::TableBuilder::add`]) gives each variable a handle of its type: [`Real`],
//! [`Integer`], [`Boolean`], or [`Choice`] of a choice type ([`crate::Choice`]). An FMU keeps them in its
//! value-reference struct and reads and writes by them, `v[h]` for a Real, Integer or Boolean and
//! [`Values::choice`] / [`Values::set_choice`] for a choice, so a Real cannot be read as an Integer nor an
//! enumeration as a bare number. Handles are made by the builder only (they hold a value reference of
//! the table they came from).

use crate::choice::Choice as ChoiceType;
use crate::instance::{Failure, Values};
use std::marker::PhantomData;
use std::ops::{Index, IndexMut};

/// The handle of a Real variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Real(u32);

/// The handle of an Integer variable (not an enumeration: that is a [`Choice`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Integer(u32);

/// The handle of a Boolean variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Boolean(u32);

/// The handle of an enumeration variable whose items are those of the choice type `E`; it also holds the
/// variable's name, for the message of a value that is no item ([`Values::choice`]).
pub struct Choice<E: ChoiceType> {
    vr: u32,
    name: &'static str,
    choice: PhantomData<fn() -> E>,
}

impl<E: ChoiceType> Clone for Choice<E> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<E: ChoiceType> Copy for Choice<E> {}

impl<E: ChoiceType> std::fmt::Debug for Choice<E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Choice<{}>({}, {})", E::ENUMERATION.name, self.vr, self.name)
    }
}

impl<E: ChoiceType> Choice<E> {
    pub(crate) fn named(name: &'static str) -> Self {
        Choice { vr: 0, name, choice: PhantomData }
    }

    /// The value reference (an Integer one).
    pub fn vr(self) -> u32 {
        self.vr
    }

    /// The variable's name.
    pub fn name(self) -> &'static str {
        self.name
    }
}

mod sealed {
    pub trait Sealed {}
}

/// What the four handle types share: the value reference. Implemented by them only.
pub trait Handle: Copy + sealed::Sealed {
    /// The value reference (in the handle's value-reference space).
    fn vr(self) -> u32;
    #[doc(hidden)]
    fn with_vr(self, vr: u32) -> Self;
}

macro_rules! plain_handle {
    ($($h:ident),+) => {$(
        impl sealed::Sealed for $h {}
        impl Handle for $h {
            fn vr(self) -> u32 {
                self.0
            }
            fn with_vr(self, vr: u32) -> Self {
                $h(vr)
            }
        }
        impl $h {
            pub(crate) const UNSET: $h = $h(0);

            /// The value reference.
            pub fn vr(self) -> u32 {
                self.0
            }
        }
    )+};
}

plain_handle!(Real, Integer, Boolean);

impl<E: ChoiceType> sealed::Sealed for Choice<E> {}

impl<E: ChoiceType> Handle for Choice<E> {
    fn vr(self) -> u32 {
        self.vr
    }
    fn with_vr(self, vr: u32) -> Self {
        Choice { vr, ..self }
    }
}

impl Index<Real> for Values {
    type Output = f64;
    fn index(&self, h: Real) -> &f64 {
        &self.reals[h.0 as usize]
    }
}

impl IndexMut<Real> for Values {
    fn index_mut(&mut self, h: Real) -> &mut f64 {
        &mut self.reals[h.0 as usize]
    }
}

impl Index<Integer> for Values {
    type Output = i32;
    fn index(&self, h: Integer) -> &i32 {
        &self.integers[h.0 as usize]
    }
}

impl IndexMut<Integer> for Values {
    fn index_mut(&mut self, h: Integer) -> &mut i32 {
        &mut self.integers[h.0 as usize]
    }
}

impl Index<Boolean> for Values {
    type Output = bool;
    fn index(&self, h: Boolean) -> &bool {
        &self.booleans[h.0 as usize]
    }
}

impl IndexMut<Boolean> for Values {
    fn index_mut(&mut self, h: Boolean) -> &mut bool {
        &mut self.booleans[h.0 as usize]
    }
}

impl Values {
    /// The item of the enumeration variable `h`. A value that is no item (`fmi2SetInteger` and the table's
    /// start values allow none, but a restored FMU state is only as good as its bytes) is an error naming
    /// the variable, fmi2Error.
    pub fn choice<E: ChoiceType>(&self, h: Choice<E>) -> Result<E::Item, Failure> {
        let x = self.integers[h.vr as usize];
        E::item(x).ok_or_else(|| {
            Failure::Error(format!("{} = {} is not an item of {} ({})", h.name, x, E::ENUMERATION.name, E::ENUMERATION.item_list("=")))
        })
    }

    /// Writes `item` to the enumeration variable `h` (an output).
    pub fn set_choice<E: ChoiceType>(&mut self, h: Choice<E>, item: E::Item) {
        self.integers[h.vr as usize] = E::value(item);
    }

    /// The FMI value of the enumeration variable `h` as it is, item or not (for messages).
    pub fn choice_value<E: ChoiceType>(&self, h: Choice<E>) -> i32 {
        self.integers[h.vr as usize]
    }

    /// [`Values::input_derivative`] of the Real input `h`.
    pub fn input_derivative_of(&self, h: Real, order: u32) -> Option<f64> {
        self.input_derivative(h.0, order)
    }
}
