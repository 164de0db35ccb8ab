//! The .fmu's `documentation/index.html`, from the same [`Description`] as the XML.

use crate::description::{Description, Start, Type};
use crate::markup::{esc, num};
use std::fmt::Write as _;

/// A small HTML page for the .fmu's `documentation/index.html`: the variable table with units.
pub fn documentation_html(d: &Description, extra_html: &str) -> String {
    let mut h = String::new();
    let _ = writeln!(h, "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>{}</title></head><body>", esc(d.model_name));
    let _ = writeln!(h, "<h1>{}</h1><p>{}</p>{}", esc(d.model_name), esc(d.description), extra_html);
    let _ = writeln!(h, "<table border=\"1\"><tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>start</th><th>unit</th><th>min</th><th>max</th><th>description</th></tr>");
    for v in &d.variables {
        let ty = match v.ty {
            Type::Real => "Real".to_string(),
            Type::Integer => "Integer".to_string(),
            Type::Boolean => "Boolean".to_string(),
            Type::Enumeration(k) => {
                let e = &d.enumerations[k];
                format!("{} ({})", e.name, e.item_list("="))
            }
        };
        let start = match v.start {
            Start::Real(s) => num(s),
            Start::Integer(s) => s.to_string(),
            Start::Boolean(s) => s.to_string(),
            Start::None => String::new(),
        };
        let f = |o: Option<f64>| o.map(num).unwrap_or_default();
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&v.name),
            v.causality.name(),
            v.variability.name(),
            esc(&ty),
            start,
            esc(v.unit),
            f(v.min),
            f(v.max),
            esc(&v.description)
        );
    }
    let _ = writeln!(h, "</table></body></html>");
    h
}
