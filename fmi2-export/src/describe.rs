//! The command line of each FMU crate's `<crate>-describe` binary: the generated files, for `cargo xtask fmu`
//! (an FMU's cdylib cannot be linked into xtask, see the README's layout).

use crate::Model;

/// The `main` of each FMU crate's `<crate>-describe` binary, which `cargo xtask fmu` runs to get
/// the generated files: `model-description` prints modelDescription.xml, `documentation` the
/// HTML page (with `extra_html` about the model), `guid` the GUID.
pub fn main<M: Model>(extra_html: &str) {
    let d = M::description();
    if let Err(e) = d.validate() {
        eprintln!("{}: invalid variable table: {}", d.model_identifier, e);
        std::process::exit(1);
    }
    match std::env::args().nth(1).as_deref() {
        Some("model-description") => print!("{}", crate::xml::model_description(d, d.guid())),
        Some("documentation") => print!("{}", crate::html::documentation_html(d, extra_html)),
        Some("guid") => println!("{}", d.guid()),
        _ => {
            eprintln!("usage: {}-describe model-description | documentation | guid", d.model_identifier);
            std::process::exit(2);
        }
    }
}
