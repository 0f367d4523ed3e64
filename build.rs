//! Turns every `modelDescription/*.xml` into `$OUT_DIR/<modelIdentifier>.rs` with the
//! `sbw4ws-codegen` crate (reading, the FMI rules the code relies on, and the generated
//! module; see `codegen/src/lib.rs`). A malformed or inconsistent XML stops the build with
//! a message naming the file, the line and the rule. An FMU's documentation page,
//! `docs/fmu/<modelIdentifier>.html`, is included by the generated module when present.

use std::path::{Path, PathBuf};

#[path = "build/sbw_vehicle.rs"]
mod sbw_vehicle;

fn main() {
    let root = PathBuf::from(env("CARGO_MANIFEST_DIR"));
    let dir = root.join("modelDescription");
    let out = PathBuf::from(env("OUT_DIR"));
    println!("cargo:rerun-if-changed={}", dir.display());
    println!("cargo:rerun-if-changed={}", root.join("docs/fmu").display());
    for file in model_descriptions(&dir) {
        println!("cargo:rerun-if-changed={}", file.display());
        module(&root, &file, &out);
    }
    // The whole car: its XML generated from the SSD, the ties and the XMLs above.
    module(&root, &sbw_vehicle::generate(&dir, &out), &out);
}

/// Writes `$OUT_DIR/<stem>.rs` for the model description `file`.
fn module(root: &Path, file: &Path, out: &Path) {
    let stem = file
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    let text =
        std::fs::read_to_string(file).unwrap_or_else(|e| fail(file, &format!("cannot read: {e}")));
    let mut code = sbw4ws_codegen::process(stem, &file.display().to_string(), &text)
        .unwrap_or_else(|e| fail(file, &e.to_string()));
    code.push_str(&documentation(root, stem));
    let target = out.join(format!("{stem}.rs"));
    std::fs::write(&target, code).unwrap_or_else(|e| fail(&target, &format!("cannot write: {e}")));
}

/// The XML files of `dir`, sorted.
fn model_descriptions(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| fail(dir, &format!("cannot list the folder: {e}")))
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .collect();
    files.sort();
    files
}

/// `DOCUMENTATION`: the FMU's HTML page, or empty when it has none (yet).
fn documentation(root: &Path, stem: &str) -> String {
    let page = root.join("docs/fmu").join(format!("{stem}.html"));
    if page.is_file() {
        format!(
            "/// The FMU's documentation page (docs/fmu/{stem}.html).\npub const DOCUMENTATION: &str = include_str!({:?});\n",
            page.display().to_string()
        )
    } else {
        "/// The FMU has no documentation page in docs/fmu/ yet.\npub const DOCUMENTATION: &str = \"\";\n".to_string()
    }
}

fn env(name: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| panic!("build.rs: {name} is not set"))
}

fn fail(file: &Path, message: &str) -> ! {
    panic!(
        "\n\nmodel description error in {}: {message}\n",
        file.display()
    );
}
