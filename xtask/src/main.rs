//! `cargo xtask fmu`: builds every FMU's cdylib in release mode, writes its generated
//! `modelDescription.xml` into `modelDescription/<Name>.xml` (committed, so interface changes
//! show in review), and zips `target/fmu/<Name>.fmu` with
//! `binaries/linux64/<modelIdentifier>.so`, `modelDescription.xml` and `documentation/`.
//!
//! That a committed XML is stale is caught by each FMU crate's `committed_model_description_is_current` test.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{exit, Command};

/// (cargo package, library file stem, FMU name = modelIdentifier).
const FMUS: &[(&str, &str, &str)] = &[
    ("fmu-muscle", "fmu_muscle", "Musculotendon"),
    ("fmu-stress", "fmu_stress", "TibiaStress"),
    ("fmu-ocular", "fmu_ocular", "OcularPlant"),
    ("fmu-gait", "fmu_gait", "GaitSkeleton"),
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").to_path_buf()
}

fn fail(msg: &str) -> ! {
    eprintln!("xtask: {}", msg);
    exit(1)
}

fn cargo() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

fn run(cmd: &mut Command) -> Vec<u8> {
    let out = cmd.output().unwrap_or_else(|e| fail(&format!("cannot run {:?}: {}", cmd, e)));
    if !out.status.success() {
        std::io::stderr().write_all(&out.stderr).ok();
        fail(&format!("{:?} failed", cmd));
    }
    out.stdout
}

/// The generated XML and HTML of one FMU, from its own `describe` binary (a binary per FMU
/// crate, because two FMU crates cannot be linked into one program: both define fmi2DoStep).
fn describe(pkg: &str, what: &str) -> String {
    let bin = root().join("target/release").join(format!("{}-describe", pkg));
    String::from_utf8(run(Command::new(bin).arg(what))).unwrap_or_else(|_| fail("describe output is not UTF-8"))
}

fn build() {
    let mut cmd = cargo();
    cmd.current_dir(root()).args(["build", "--release", "--quiet"]);
    for (pkg, _, _) in FMUS {
        cmd.args(["-p", pkg]);
    }
    let status = cmd.status().unwrap_or_else(|e| fail(&format!("cannot run cargo: {}", e)));
    if !status.success() {
        fail("cargo build failed");
    }
}

fn package(pkg: &str, stem: &str, name: &str) -> PathBuf {
    let xml = describe(pkg, "model-description");
    let html = describe(pkg, "documentation");
    let md_dir = root().join("modelDescription");
    std::fs::create_dir_all(&md_dir).unwrap_or_else(|e| fail(&e.to_string()));
    std::fs::write(md_dir.join(format!("{}.xml", name)), &xml).unwrap_or_else(|e| fail(&e.to_string()));

    let so = root().join("target/release").join(format!("lib{}.so", stem));
    let lib = std::fs::read(&so).unwrap_or_else(|e| fail(&format!("{}: {}", so.display(), e)));
    let out_dir = root().join("target/fmu");
    std::fs::create_dir_all(&out_dir).unwrap_or_else(|e| fail(&e.to_string()));
    let path = out_dir.join(format!("{}.fmu", name));
    let file = std::fs::File::create(&path).unwrap_or_else(|e| fail(&format!("{}: {}", path.display(), e)));
    let mut z = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let mut add = |p: &str, data: &[u8]| {
        z.start_file(p, opts).unwrap_or_else(|e| fail(&e.to_string()));
        z.write_all(data).unwrap_or_else(|e| fail(&e.to_string()));
    };
    add("modelDescription.xml", xml.as_bytes());
    add(&format!("binaries/linux64/{}.so", name), &lib);
    add("documentation/index.html", html.as_bytes());
    z.finish().unwrap_or_else(|e| fail(&e.to_string()));
    path
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("fmu") => {
            build();
            for (pkg, stem, name) in FMUS {
                let p = package(pkg, stem, name);
                println!("{}", p.strip_prefix(root()).unwrap_or(&p).display());
            }
        }
        _ => fail("usage: cargo xtask fmu"),
    }
}
