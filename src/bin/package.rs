//! The packager: writes `dist/<modelIdentifier>.fmu` for every FMU of the registry (FMI 2.0
//! section 2.3, the FMU archive): `modelDescription.xml` (the source XML with
//! `generationDateAndTime` set from the commit time), the shared libraries under
//! `binaries/<platform>/` (`linux64` `.so`, and `win64` `.dll`, `darwin64` `.dylib` when
//! those builds are given), `documentation/index.html` generated from the same variable table
//! the code uses, and `documentation/build-info.txt` saying how each binary was built, what it
//! needs and how it is tested. An FMU with String parameters (files it may read, e.g.
//! Vehicle4WS's `tyre_file_front`) also carries the repository's `resources/` folder under
//! `resources/` (FMI 2.0 section 2.3: the folder `fmuResourceLocation` points to), so
//! relative names such as `tyres/paper_front.tir` resolve inside the unzipped FMU.
//!
//! It then writes `dist/SbwVehicle.ssp` (SSP 1.0): `SystemStructure.ssd` from
//! `modelDescription/SbwVehicle.ssd`, every FMU it references under `resources/`, the
//! parameter set its ParameterBinding references (`resources/SbwVehicle.ssv`, the default
//! lane change, SSP 1.0 section 7) and the car's ties (`resources/SbwVehicle.ties`), so
//! that the SSP alone carries everything a master needs; and `dist/packaged-with.txt`, its
//! own arguments one per line, so a test can package again from the same inputs and compare.
//!
//! The archives are deterministic: entries in sorted order, fixed timestamps (1980-01-01) and
//! permissions, and a generation date taken from `SOURCE_DATE_EPOCH` or the last commit, never
//! the clock, so two builds from the same sources give byte-identical files.
//!
//! Usage: `package [--linux64 LIB.so] [--win64 LIB.dll] [--darwin64 LIB.dylib]
//! [--built-with PLATFORM=TEXT] [--needs PLATFORM=TEXT] [--date YYYY-MM-DDThh:mm:ssZ] [--out dist]`

#[path = "package/build_info.rs"]
mod build_info;
#[path = "package/documentation.rs"]
mod documentation;

use build_info::{Binary, Platform};
use sbw4ws::fmi::variables::{Causality, Kind, ModelDescription};
use sbw4ws::fmus::REGISTRY;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

const USAGE: &str = "usage: package [--linux64 LIB.so] [--win64 LIB.dll] [--darwin64 LIB.dylib] \
[--built-with PLATFORM=TEXT] [--needs PLATFORM=TEXT] [--date YYYY-MM-DDThh:mm:ssZ] [--out DIR]
  --lib is another name for --linux64; PLATFORM is linux64, win64 or darwin64; without --date
  the generation date is SOURCE_DATE_EPOCH, else the last commit's time (git), else none.";

struct Options {
    binaries: Vec<Binary>,
    date: Option<String>,
    out: PathBuf,
    /// The arguments that define the output (all but `--out`), recorded in
    /// `packaged-with.txt`.
    recorded: Vec<String>,
}

fn parse_options() -> Result<Options, String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut out = root.join("dist");
    let mut date = None;
    let mut paths: Vec<(Platform, PathBuf)> = Vec::new();
    let mut texts: Vec<(&str, Platform, String)> = Vec::new();
    let mut recorded = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = || args.next().ok_or(format!("{arg} needs a value"));
        let platform_path = |name: &str| Platform::from_option(name);
        match arg.as_str() {
            "--out" => {
                out = value()?.into();
                continue;
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                std::process::exit(0);
            }
            "--date" => {
                let d = value()?;
                build_info::check_date(&d)?;
                recorded.extend([arg.clone(), d.clone()]);
                date = Some(d);
            }
            "--built-with" | "--needs" => {
                let v = value()?;
                let (platform, text) = v
                    .split_once('=')
                    .ok_or(format!("{arg} needs PLATFORM=TEXT, got {v:?}"))?;
                let platform = Platform::from_name(platform)
                    .ok_or(format!("{arg}: unknown platform {platform:?}"))?;
                let kind = if arg == "--built-with" {
                    "built"
                } else {
                    "needs"
                };
                texts.push((kind, platform, text.to_string()));
                recorded.extend([arg.clone(), v]);
            }
            other => match platform_path(other) {
                Some(platform) => {
                    let path = value()?;
                    recorded.extend([arg.clone(), path.clone()]);
                    paths.retain(|(p, _)| *p != platform);
                    paths.push((platform, path.into()));
                }
                None => return Err(format!("unknown argument {other:?} (try --help)")),
            },
        }
    }
    if !paths.iter().any(|(p, _)| *p == Platform::Linux64) {
        let lib = root.join("target/release/libsbw4ws.so");
        paths.push((Platform::Linux64, lib));
    }
    let mut binaries = Vec::new();
    for (platform, path) in paths {
        let text = |kind: &str| {
            texts
                .iter()
                .rev()
                .find(|(k, p, _)| *k == kind && *p == platform)
                .map(|(_, _, t)| t.clone())
        };
        binaries.push(Binary {
            platform,
            data: std::fs::read(&path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?,
            built_with: text("built").unwrap_or_else(|| "not recorded".into()),
            needs: text("needs").unwrap_or_else(|| platform.default_needs().into()),
        });
    }
    for (_, platform, _) in &texts {
        if !binaries.iter().any(|b| b.platform == *platform) {
            return Err(format!(
                "--built-with/--needs for {} but no {} binary given",
                platform.name(),
                platform.name()
            ));
        }
    }
    binaries.sort_by_key(|b| b.platform);
    Ok(Options {
        binaries,
        date,
        out,
        recorded,
    })
}

fn main() {
    if let Err(message) = parse_options().and_then(|o| run(&o)) {
        eprintln!("package: {message}");
        std::process::exit(1);
    }
}

fn run(options: &Options) -> Result<(), String> {
    let date = match &options.date {
        Some(d) => Some(d.clone()),
        None => build_info::source_date()?,
    };
    if date.is_none() {
        eprintln!(
            "package: note: no SOURCE_DATE_EPOCH and no git commit: modelDescription.xml gets no generationDateAndTime"
        );
    }
    std::fs::create_dir_all(&options.out)
        .map_err(|e| format!("cannot create {}: {e}", options.out.display()))?;
    let resources = resource_entries(&Path::new(env!("CARGO_MANIFEST_DIR")).join("resources"))?;
    let mut written = Vec::new();
    for registration in REGISTRY {
        let md = registration.description;
        let xml = build_info::with_generation_date(md.xml, date.as_deref())
            .map_err(|e| format!("{}: {e}", md.identifier))?;
        let mut entries: Vec<(String, Vec<u8>)> = vec![
            ("modelDescription.xml".into(), xml.into_bytes()),
            (
                "documentation/index.html".into(),
                documentation::page(registration, &options.binaries, date.as_deref()).into_bytes(),
            ),
            (
                "documentation/build-info.txt".into(),
                build_info::text(md.identifier, &options.binaries, date.as_deref()).into_bytes(),
            ),
        ];
        for binary in &options.binaries {
            entries.push((binary.platform.entry(md.identifier), binary.data.clone()));
        }
        if reads_files(md) {
            entries.extend(resources.iter().cloned());
        }
        let path = options.out.join(format!("{}.fmu", md.identifier));
        write_archive(&path, entries)?;
        println!("wrote {}", path.display());
        written.push((md.identifier, path));
    }
    write_system(&options.out, &written)?;
    let record = options.out.join("packaged-with.txt");
    let mut lines = options.recorded.clone();
    if options.date.is_none() {
        lines.extend(date.iter().flat_map(|d| ["--date".to_string(), d.clone()]));
    }
    std::fs::write(
        &record,
        lines.iter().map(|l| format!("{l}\n")).collect::<String>(),
    )
    .map_err(|e| format!("cannot write {}: {e}", record.display()))
}

/// Whether the FMU has String parameters, which may name files of its resources folder.
fn reads_files(md: &ModelDescription) -> bool {
    md.variables
        .iter()
        .any(|v| v.kind == Kind::String && v.causality == Causality::Parameter)
}

/// Every file under `dir`, as archive entries `resources/<path>` with `/` separators.
fn resource_entries(dir: &Path) -> Result<Vec<(String, Vec<u8>)>, String> {
    let mut entries = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(folder) = pending.pop() {
        let listing = std::fs::read_dir(&folder)
            .map_err(|e| format!("cannot list {}: {e}", folder.display()))?;
        for entry in listing {
            let path = entry
                .map_err(|e| format!("cannot list {}: {e}", folder.display()))?
                .path();
            if path.is_dir() {
                pending.push(path);
                continue;
            }
            let relative = path.strip_prefix(dir).map_err(|e| e.to_string())?;
            let name: Vec<String> = relative
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            let data =
                std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            entries.push((format!("resources/{}", name.join("/")), data));
        }
    }
    entries.sort();
    Ok(entries)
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
