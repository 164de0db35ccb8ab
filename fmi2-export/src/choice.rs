//! Choices: an FMU's enumeration types as Rust enums.
//!
//! A choice type implements [`Choice`] once, through the [`crate::choice!`] macro: the items' names and
//! descriptions in declaration order, and the two-way map between an item and its FMI value (item k, from
//! 0, is the value k + 1). The variable table takes the [`Enumeration`] it writes from it
//! ([`crate::Var::choice`]); the model reads the item back with [`crate::Values::choice`], which refuses a
//! value that is no item, so no FMU compares an Integer with a magic number.

use crate::description::Enumeration;

/// An enumeration type of an FMU. Implement it with [`crate::choice!`].
pub trait Choice: 'static {
    /// What an item is in Rust: the enum itself, or an existing enum (e.g. of the physics crate) this type
    /// is the FMI choice of.
    type Item: Copy + std::fmt::Debug;
    /// The enumeration type as the XML and the HTML page write it (`item_list`), its items in order.
    const ENUMERATION: Enumeration;
    /// The FMI value (from 1) of `item`.
    fn value(item: Self::Item) -> i32;
    /// The item of the FMI value `value`, if it is one.
    fn item(value: i32) -> Option<Self::Item>;
}

/// Declares a choice type and implements [`Choice`] for it. Two forms:
///
/// A new enum, whose variants are the items in order:
/// ```
/// fmi2_export::choice! {
///     /// How the muscle contracts.
///     pub enum Contraction = "Contraction": "Contraction dynamics" {
///         Massless = "massless": "No fibre mass",
///         WithMass = "with_mass": "Fibre mass",
///     }
/// }
/// use fmi2_export::Choice;
/// assert_eq!(Contraction::value(Contraction::WithMass), 2);
/// assert_eq!(Contraction::item(1), Some(Contraction::Massless));
/// assert_eq!(Contraction::item(3), None);
/// assert_eq!(Contraction::ENUMERATION.item_list("="), "1=massless, 2=with_mass");
/// ```
///
/// The choice of an existing field-less enum (one of another crate, which cannot implement this crate's
/// trait itself): a marker type whose items are that enum's variants, every one of them listed (the map is
/// a `match`, so a variant added later is a compile error here):
/// ```
/// fmi2_export::choice! {
///     pub enum OrderingChoice for std::cmp::Ordering = "Ordering": "How two values compare" {
///         Less = "less": "",
///         Equal = "equal": "",
///         Greater = "greater": "",
///     }
/// }
/// use fmi2_export::Choice;
/// assert_eq!(OrderingChoice::value(std::cmp::Ordering::Greater), 3);
/// assert_eq!(OrderingChoice::item(2), Some(std::cmp::Ordering::Equal));
/// ```
#[macro_export]
macro_rules! choice {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident = $enum_name:literal : $enum_description:literal {
            $( $(#[$variant_meta:meta])* $variant:ident = $item:literal : $item_description:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        $vis enum $name {
            $( $(#[$variant_meta])* $variant ),+
        }

        impl $crate::Choice for $name {
            type Item = $name;
            const ENUMERATION: $crate::Enumeration =
                $crate::Enumeration { name: $enum_name, description: $enum_description, items: &[$(($item, $item_description)),+] };
            fn value(item: $name) -> i32 {
                item as i32 + 1
            }
            fn item(value: i32) -> Option<$name> {
                const ITEMS: &[$name] = &[$($name::$variant),+];
                usize::try_from(value).ok().and_then(|k| k.checked_sub(1)).and_then(|k| ITEMS.get(k)).copied()
            }
        }
    };
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident for $ty:ty = $enum_name:literal : $enum_description:literal {
            $( $variant:ident = $item:literal : $item_description:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug)]
        $vis enum $name {}

        impl $crate::Choice for $name {
            type Item = $ty;
            const ENUMERATION: $crate::Enumeration =
                $crate::Enumeration { name: $enum_name, description: $enum_description, items: &[$(($item, $item_description)),+] };
            fn value(item: $ty) -> i32 {
                type T = $ty;
                // The items' positions, as a field-less enum's discriminants count them.
                #[allow(non_camel_case_types, clippy::enum_variant_names)]
                enum Position {
                    $($variant),+
                }
                match item {
                    $(T::$variant => Position::$variant as i32 + 1),+
                }
            }
            fn item(value: i32) -> Option<$ty> {
                type T = $ty;
                const ITEMS: &[T] = &[$(T::$variant),+];
                usize::try_from(value).ok().and_then(|k| k.checked_sub(1)).and_then(|k| ITEMS.get(k)).copied()
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::Choice;

    crate::choice! {
        enum Abc = "Abc": "three letters" {
            A = "a": "first",
            B = "b": "",
            WithMass = "with_mass": "",
        }
    }

    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Foreign {
        X,
        Y,
    }

    crate::choice! {
        enum ForeignChoice for Foreign = "Foreign": "" {
            X = "x": "the x",
            Y = "y": "",
        }
    }

    #[test]
    fn items_count_from_one_in_declaration_order() {
        for (k, a) in [Abc::A, Abc::B, Abc::WithMass].into_iter().enumerate() {
            assert_eq!(Abc::value(a), k as i32 + 1);
            assert_eq!(Abc::item(k as i32 + 1), Some(a));
        }
        assert_eq!(Abc::ENUMERATION.item_list(" = "), "1 = a, 2 = b, 3 = with_mass");
        assert_eq!(Abc::ENUMERATION.items[0], ("a", "first"));
        assert_eq!((Abc::ENUMERATION.name, Abc::ENUMERATION.description), ("Abc", "three letters"));
    }

    #[test]
    fn a_value_that_is_no_item_has_none() {
        for k in [i32::MIN, -1, 0, 4, i32::MAX] {
            assert_eq!(Abc::item(k), None, "{k}");
        }
        assert_eq!(ForeignChoice::item(0), None);
        assert_eq!(ForeignChoice::item(3), None);
    }

    #[test]
    fn an_existing_enum_maps_both_ways() {
        assert_eq!((ForeignChoice::value(Foreign::X), ForeignChoice::value(Foreign::Y)), (1, 2));
        assert_eq!((ForeignChoice::item(1), ForeignChoice::item(2)), (Some(Foreign::X), Some(Foreign::Y)));
        assert_eq!(ForeignChoice::ENUMERATION.item_list("="), "1=x, 2=y");
    }
}
