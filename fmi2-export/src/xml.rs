//! `modelDescription.xml` writer (FMI 2.0, Co-Simulation), from a [`Description`].
//!
//! Written by hand rather than with an XML crate: the document is flat, its element order is
//! fixed by the FMI 2.0 schema, and the only escaping needed is the five XML entities.

use crate::capabilities::{LayerCapabilities, LAYER};
use crate::description::{Causality, Description, Initial, Space, Start, Type, Variability, LOG_CATEGORIES, RELEASE, UNITS};
use crate::markup::{esc, num};
use std::fmt::Write as _;

/// The description of an enumeration variable, with its items: "... (1 = massless, 2 = with_mass)".
pub fn enumeration_description(description: &str, e: &crate::description::Enumeration) -> String {
    format!("{} ({})", description, e.item_list(" = "))
}

/// The whole document. `guid` is written as given (empty while the GUID itself is computed).
pub fn model_description(d: &Description, guid: &str) -> String {
    let mut x = String::new();
    write_model_description(&mut x, d, guid);
    x
}

/// [`model_description`] into any writer (the GUID's hash takes it as it is written, without the text).
pub fn write_model_description(w: &mut impl std::fmt::Write, d: &Description, guid: &str) {
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" author="{}" version="{}" generationTool="fmi2-export (this repository)" generationDateAndTime="{}" variableNamingConvention="structured">"#,
        esc(d.model_name),
        esc(guid),
        esc(d.description),
        esc(d.author),
        esc(d.version),
        RELEASE.date_and_time
    );
    // Capability flags (crate::capabilities): the layer's, the two the model declares among them in the
    // schema's order.
    let c = &d.capabilities;
    let _ = write!(w, r#"  <CoSimulation modelIdentifier="{}""#, esc(d.model_identifier));
    let layer = LAYER.attributes();
    let (before, after) = layer.split_at(LayerCapabilities::BEFORE_MODEL);
    for (name, value) in before {
        let _ = write!(w, r#" {}="{}""#, name, value);
    }
    let _ =
        write!(w, r#" canInterpolateInputs="{}" maxOutputDerivativeOrder="{}""#, c.can_interpolate_inputs(), c.max_output_derivative_order);
    for (name, value) in after {
        let _ = write!(w, r#" {}="{}""#, name, value);
    }
    let _ = writeln!(w, "/>");

    // Units actually used, in the order of UNITS.
    let used: Vec<_> = UNITS.iter().filter(|u| d.variables.iter().any(|v| v.unit == u.name)).collect();
    if !used.is_empty() {
        let _ = writeln!(w, "  <UnitDefinitions>");
        for u in used {
            let names = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
            let mut attrs = String::new();
            for (n, e) in names.iter().zip(u.base.iter()) {
                if *e != 0 {
                    let _ = write!(attrs, r#" {}="{}""#, n, e);
                }
            }
            if u.factor != 1.0 {
                let _ = write!(attrs, r#" factor="{}""#, num(u.factor));
            }
            if u.offset != 0.0 {
                let _ = write!(attrs, r#" offset="{}""#, num(u.offset));
            }
            let _ = write!(w, r#"    <Unit name="{}"><BaseUnit{}/>"#, esc(u.name), attrs);
            if let Some((dn, f)) = u.display {
                let _ = write!(w, r#"<DisplayUnit name="{}" factor="{}"/>"#, esc(dn), num(f));
            }
            let _ = writeln!(w, "</Unit>");
        }
        let _ = writeln!(w, "  </UnitDefinitions>");
    }

    // Enumerations are written as Integer variables with min/max and their items in the
    // description: libcosim (and other masters) ignore FMI 2.0 Enumeration variables, which would
    // leave their parameters unsettable there; an Integer works in every master.

    let _ = writeln!(w, "  <LogCategories>");
    for (n, desc) in LOG_CATEGORIES {
        let _ = writeln!(w, r#"    <Category name="{}" description="{}"/>"#, n, esc(desc));
    }
    let _ = writeln!(w, "  </LogCategories>");

    let e = &d.default_experiment;
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" tolerance="{}" stepSize="{}"/>"#,
        num(e.start_time),
        num(e.stop_time),
        num(e.tolerance),
        num(e.step_size)
    );

    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in d.variables.iter().enumerate() {
        let _ = writeln!(w, "    <!-- index {} -->", i + 1);
        let _ = write!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" causality="{}" variability="{}""#,
            esc(&v.name),
            v.vr,
            v.causality.name(),
            v.variability.name()
        );
        let desc = match v.ty {
            Type::Enumeration(k) => std::borrow::Cow::Owned(enumeration_description(&v.description, &d.enumerations[k])),
            _ => std::borrow::Cow::Borrowed(v.description.as_ref()),
        };
        let _ = writeln!(w, r#" description="{}">"#, esc(&desc));
        let mut a = String::new();
        match v.start {
            Start::Real(s) => {
                let _ = write!(a, r#" start="{}""#, num(s));
            }
            Start::Integer(s) => {
                let _ = write!(a, r#" start="{}""#, s);
            }
            Start::Boolean(s) => {
                let _ = write!(a, r#" start="{}""#, s);
            }
            Start::None => {}
        }
        let tag = match v.ty {
            Type::Real => {
                if !v.unit.is_empty() {
                    let _ = write!(a, r#" unit="{}""#, esc(v.unit));
                }
                if let Some(m) = v.min {
                    let _ = write!(a, r#" min="{}""#, num(m));
                }
                if let Some(m) = v.max {
                    let _ = write!(a, r#" max="{}""#, num(m));
                }
                if let Some(m) = v.nominal {
                    let _ = write!(a, r#" nominal="{}""#, num(m));
                }
                "Real".to_string()
            }
            Type::Integer => {
                if let Some(m) = v.min {
                    let _ = write!(a, r#" min="{}""#, m as i64);
                }
                if let Some(m) = v.max {
                    let _ = write!(a, r#" max="{}""#, m as i64);
                }
                "Integer".to_string()
            }
            Type::Enumeration(k) => {
                let _ = write!(a, r#" min="1" max="{}""#, d.enumerations[k].items.len());
                "Integer".to_string()
            }
            Type::Boolean => "Boolean".to_string(),
        };
        let _ = writeln!(w, "      <{}{}/>", tag, a);
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");

    // ModelStructure. Indices are 1-based positions in ModelVariables.
    // the 1-based index of each Real value reference (the first variable with it)
    let mut real_index: Vec<Option<usize>> = Vec::new();
    for (i, v) in d.variables.iter().enumerate().filter(|(_, v)| v.space() == Space::Real) {
        let k = v.vr as usize;
        if k >= real_index.len() {
            real_index.resize(k + 1, None);
        }
        real_index[k] = real_index[k].or(Some(i + 1));
    }
    let index_of_real_vr = |vr: u32| real_index.get(vr as usize).copied().flatten();
    let _ = writeln!(w, "  <ModelStructure>");
    let outputs: Vec<_> = d.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).collect();
    if !outputs.is_empty() {
        let _ = writeln!(w, "    <Outputs>");
        // the same dependency list (one static list, as TibiaStress's 1,628 outputs share) is written once
        let mut last: (&[u32], String) = (&[], String::new());
        for (i, v) in &outputs {
            let deps: &[u32] = &v.depends_on;
            if !std::ptr::eq(deps, last.0) || last.1.is_empty() && !deps.is_empty() {
                let list: Vec<String> = deps.iter().filter_map(|&vr| index_of_real_vr(vr)).map(|p| p.to_string()).collect();
                last = (deps, list.join(" "));
            }
            let _ = writeln!(w, r#"      <Unknown index="{}" dependencies="{}"/>"#, i + 1, last.1);
        }
        let _ = writeln!(w, "    </Outputs>");
    }
    // InitialUnknowns: outputs and calculated parameters with initial approx/calculated. In
    // initialization mode they are computed from every input and every exact parameter (the
    // equilibrium solve uses them all), so that is what the dependencies say.
    let knowns: String = d
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Input || (v.initial() == Some(Initial::Exact) && v.variability != Variability::Constant))
        .map(|(i, _)| (i + 1).to_string())
        .collect::<Vec<_>>()
        .join(" ");
    let initial_unknowns: Vec<_> = d
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            matches!(v.causality, Causality::Output | Causality::CalculatedParameter)
                && matches!(v.initial(), Some(Initial::Approx) | Some(Initial::Calculated))
        })
        .collect();
    if !initial_unknowns.is_empty() {
        let _ = writeln!(w, "    <InitialUnknowns>");
        for (i, _) in initial_unknowns {
            let _ = writeln!(w, r#"      <Unknown index="{}" dependencies="{}"/>"#, i + 1, knowns);
        }
        let _ = writeln!(w, "    </InitialUnknowns>");
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
}
