//! Generates the IMC codec of the spec named by `IMC_SPEC` into `OUT_DIR` with the
//! installed `imcgen` (or the program `IMCGEN` names), on the first build and again
//! whenever the spec, or either variable, changes. imcgen rewrites only the files
//! whose bytes change, so an unchanged spec leaves the build as it was.

use std::env;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-env-changed=IMC_SPEC");
    println!("cargo:rerun-if-env-changed=IMCGEN");
    let Some(spec) = env::var_os("IMC_SPEC").map(PathBuf::from) else {
        panic!(
            "imc: set IMC_SPEC to your IMC.xml, e.g. in .cargo/config.toml: \
             [env] IMC_SPEC = {{ value = \"IMC.xml\", relative = true }}"
        );
    };
    let spec = env::current_dir().map_or(spec.clone(), |d| d.join(&spec));
    println!("cargo:rerun-if-changed={}", spec.display());
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR")).join("imcgen");
    let imcgen = env::var_os("IMCGEN").unwrap_or_else(|| "imcgen".into());
    let status = Command::new(&imcgen)
        .args(["generate", "--backend", "rust", "--spec"])
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .status()
        .unwrap_or_else(|e| panic!("imc: could not run {imcgen:?} ({e}): is imcgen installed?"));
    assert!(
        status.success(),
        "imc: imcgen generate failed on {}",
        spec.display()
    );
    write_root(&out.join("rust").join("src"));
}

/// The generated crate root without its banner, crate docs and inner attributes
/// (src/lib.rs here has its own), beside it so that its `mod` items resolve there.
fn write_root(src: &Path) {
    let lib = fs::read_to_string(src.join("lib.rs")).expect("imcgen wrote src/lib.rs");
    let body: Vec<&str> = lib
        .lines()
        .skip_while(|l| l.is_empty() || l.starts_with("//") || l.starts_with("#!"))
        .collect();
    let text = body.join("\n") + "\n";
    let path = src.join("crate_items.rs");
    if fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
        fs::write(&path, text).expect("OUT_DIR is writable");
    }
}
