//! The packager: writes `dist/<modelIdentifier>.fmu` for every FMU of the registry (FMI 2.0
//! section 2.3, the FMU archive): `modelDescription.xml`, the shared library as
//! `binaries/linux64/<modelIdentifier>.so` (and `binaries/win64/<modelIdentifier>.dll` when a
//! Windows build is given), and `documentation/index.html` generated from the same variable
//! table the code uses.
//!
//! It then writes `dist/SbwVehicle.ssp` (SSP 1.0): `SystemStructure.ssd` from
//! `modelDescription/SbwVehicle.ssd`, every FMU it references under `resources/`, the
//! parameter set its ParameterBinding references (`resources/SbwVehicle.ssv`, the default
//! lane change, SSP 1.0 section 7) and the car's ties (`resources/SbwVehicle.ties`), so
//! that the SSP alone carries everything a master needs.
//!
//! The archives are deterministic: entries in sorted order, fixed timestamps (1980-01-01) and
//! permissions, so two builds from the same sources give byte-identical files.
//!
//! Usage: `package [--lib target/release/libsbw4ws.so] [--win64 path.dll] [--out dist]`

use sbw4ws::fmi::variables::{ModelDescription, Start, VariableInfo};
use sbw4ws::fmus::{REGISTRY, Registration};
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

struct Options {
    lib: PathBuf,
    win64: Option<PathBuf>,
    out: PathBuf,
}

fn parse_options() -> Result<Options, String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut options = Options {
        lib: root.join("target/release/libsbw4ws.so"),
        win64: None,
        out: root.join("dist"),
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = || args.next().ok_or(format!("{arg} needs a value"));
        match arg.as_str() {
            "--lib" => options.lib = value()?.into(),
            "--win64" => options.win64 = Some(value()?.into()),
            "--out" => options.out = value()?.into(),
            "-h" | "--help" => {
                println!("usage: package [--lib LIB.so] [--win64 LIB.dll] [--out DIR]");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    Ok(options)
}

fn main() {
    if let Err(message) = parse_options().and_then(|o| run(&o)) {
        eprintln!("package: {message}");
        std::process::exit(1);
    }
}

fn run(options: &Options) -> Result<(), String> {
    let read = |path: &Path| {
        std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    let linux = read(&options.lib)?;
    let windows = options.win64.as_deref().map(read).transpose()?;
    std::fs::create_dir_all(&options.out)
        .map_err(|e| format!("cannot create {}: {e}", options.out.display()))?;
    let mut written = Vec::new();
    for registration in REGISTRY {
        let md = registration.description;
        let mut entries: Vec<(String, Vec<u8>)> = vec![
            ("modelDescription.xml".into(), md.xml.as_bytes().to_vec()),
            (
                "documentation/index.html".into(),
                documentation(registration).into_bytes(),
            ),
            (
                format!("binaries/linux64/{}.so", md.identifier),
                linux.clone(),
            ),
        ];
        if let Some(dll) = &windows {
            entries.push((format!("binaries/win64/{}.dll", md.identifier), dll.clone()));
        }
        let path = options.out.join(format!("{}.fmu", md.identifier));
        write_archive(&path, entries)?;
        println!("wrote {}", path.display());
        written.push((md.identifier, path));
    }
    write_system(&options.out, &written)
}

/// The system structure of the whole car.
const SYSTEM: &str = include_str!("../../modelDescription/SbwVehicle.ssd");
/// Its parameter set (the default lane change) and the car's ties, shipped beside it.
const SYSTEM_FILES: [(&str, &str); 2] = [
    (
        "resources/SbwVehicle.ssv",
        include_str!("../../modelDescription/SbwVehicle.ssv"),
    ),
    (
        "resources/SbwVehicle.ties",
        include_str!("../../modelDescription/SbwVehicle.ties"),
    ),
];

/// Writes `SbwVehicle.ssp` with the SSD and the FMUs its components reference.
fn write_system(out: &Path, fmus: &[(&str, PathBuf)]) -> Result<(), String> {
    let mut entries = vec![(
        "SystemStructure.ssd".to_string(),
        SYSTEM.as_bytes().to_vec(),
    )];
    for (name, text) in SYSTEM_FILES {
        entries.push((name.to_string(), text.as_bytes().to_vec()));
    }
    for source in SYSTEM.split("source=\"resources/").skip(1) {
        let file = source.split('"').next().unwrap_or("");
        if SYSTEM_FILES
            .iter()
            .any(|(name, _)| name.strip_prefix("resources/") == Some(file))
        {
            continue;
        }
        let identifier = file.trim_end_matches(".fmu");
        let (_, path) = fmus
            .iter()
            .find(|(id, _)| *id == identifier)
            .ok_or_else(|| {
                format!("SbwVehicle.ssd references {file}, which is not an FMU of the registry")
            })?;
        let data =
            std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        entries.push((format!("resources/{file}"), data));
    }
    let path = out.join("SbwVehicle.ssp");
    write_archive(&path, entries)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// Writes a zip archive with sorted entries and fixed metadata.
pub fn write_archive(path: &Path, mut entries: Vec<(String, Vec<u8>)>) -> Result<(), String> {
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    let failed = |e: &dyn std::fmt::Display| format!("writing {}: {e}", path.display());
    for (name, data) in entries {
        zip.start_file(name, options).map_err(|e| failed(&e))?;
        zip.write_all(&data).map_err(|e| failed(&e))?;
    }
    zip.finish().map_err(|e| failed(&e))?;
    Ok(())
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn start_text(v: &VariableInfo) -> String {
    match v.start {
        Start::None => String::new(),
        Start::Real(x) => format!("{x}"),
        Start::Integer(k) => v
            .items
            .iter()
            .find(|i| i.value == k)
            .map_or(k.to_string(), |i| format!("{k} ({})", i.name)),
        Start::Boolean(b) => b.to_string(),
        Start::String(s) => s.to_string(),
    }
}

fn range_text(v: &VariableInfo) -> String {
    let bound = |x: f64| {
        if x.is_finite() {
            format!("{x}")
        } else {
            String::new()
        }
    };
    match (v.min.is_finite(), v.max.is_finite()) {
        (false, false) => String::new(),
        _ => format!("[{}, {}]", bound(v.min), bound(v.max)),
    }
}

fn variable_table(md: &ModelDescription) -> String {
    let mut rows = String::new();
    for v in md.variables {
        let mut description = escape(v.description);
        if !v.items.is_empty() {
            let items: Vec<String> = v
                .items
                .iter()
                .map(|i| {
                    format!(
                        "{} = {}: {}",
                        i.value,
                        escape(i.name),
                        escape(i.description)
                    )
                })
                .collect();
            description.push_str(&format!("<br>{}", items.join("<br>")));
        }
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            v.value_reference,
            v.causality,
            v.variability,
            escape(v.unit),
            escape(&start_text(v)),
            escape(&range_text(v)),
            description
        ));
    }
    format!(
        "<table>\n<tr><th>name</th><th>value reference</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>range</th><th>description</th></tr>\n{rows}</table>\n"
    )
}

fn documentation(registration: &Registration) -> String {
    let md = registration.description;
    let interfaces = match (md.model_exchange, md.co_simulation) {
        (true, true) => "Model Exchange and Co-Simulation",
        (true, false) => "Model Exchange",
        _ => "Co-Simulation",
    };
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{id}</title>\n<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:2px 6px;text-align:left;vertical-align:top}}pre{{background:#f4f4f4;padding:1em}}</style>\n</head>\n<body>\n<h1>{id}</h1>\n<p>{description}</p>\n<p>FMI 2.0, {interfaces}. GUID <code>{guid}</code>. Built by sbw4ws.</p>\n{fragment}\n<h2>Variables</h2>\n{table}</body>\n</html>\n",
        id = escape(md.identifier),
        description = escape(md.description),
        guid = escape(md.guid),
        fragment = registration.documentation,
        table = variable_table(md),
    )
}
