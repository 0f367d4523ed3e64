//! Reads every `modelDescription/*.xml` with quick-xml, checks it against the rules of the
//! FMI 2.0 standard that the Rust code relies on (section 2.2: unique names, value references,
//! units, start values, causality/variability/initial combinations, the exact ModelStructure
//! sets of section 2.2.8), and writes `$OUT_DIR/<modelIdentifier>.rs` with the GUID, value
//! reference constants, start values and the variable table the FMU bindings use. A malformed
//! or inconsistent XML stops the build with a message naming the file, the line and the rule.
//!
//! Convention enforced here: `valueReference = index - 1`, i.e. the variables are numbered
//! 0, 1, 2, ... in the order they appear, so a value reference is also a table position.

use quick_xml::XmlVersion;
use quick_xml::events::{BytesStart, Event};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[path = "build/sbw_vehicle.rs"]
mod sbw_vehicle;

fn main() {
    let dir = PathBuf::from(env("CARGO_MANIFEST_DIR")).join("modelDescription");
    let out = PathBuf::from(env("OUT_DIR"));
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| fail(&dir, 0, &format!("cannot list the folder: {e}")))
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .collect();
    files.sort();
    for file in files {
        println!("cargo:rerun-if-changed={}", file.display());
        process(&file, &out);
    }
    process(&sbw_vehicle::generate(&dir, &out), &out);
}

/// Checks one model description and writes its generated Rust.
fn process(file: &Path, out: &Path) {
    let text = std::fs::read_to_string(file)
        .unwrap_or_else(|e| fail(file, 0, &format!("cannot read: {e}")));
    let md = parse(file, &text);
    check(file, &md);
    let code = generate(file, &md);
    let target = out.join(format!("{}.rs", md.identifier));
    std::fs::write(&target, code)
        .unwrap_or_else(|e| fail(&target, 0, &format!("cannot write: {e}")));
}

fn env(name: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| panic!("build.rs: {name} is not set"))
}

fn fail(file: &Path, line: usize, message: &str) -> ! {
    panic!(
        "\n\nmodel description error in {}{}: {message}\n",
        file.display(),
        if line > 0 {
            format!(" line {line}")
        } else {
            String::new()
        }
    );
}

#[derive(Default)]
struct ModelDescription {
    identifier: String,
    model_name: String,
    guid: String,
    description: String,
    model_exchange: bool,
    co_simulation: bool,
    units: BTreeSet<String>,
    enumerations: BTreeMap<String, Vec<(String, i64, String)>>,
    log_categories: Vec<String>,
    variables: Vec<Variable>,
    outputs: Vec<Unknown>,
    derivatives: Vec<Unknown>,
    initial_unknowns: Vec<Unknown>,
}

#[derive(Default, Clone)]
struct Variable {
    line: usize,
    name: String,
    value_reference: i64,
    causality: String,
    variability: String,
    initial: Option<String>,
    description: String,
    kind: String,
    declared_type: String,
    unit: String,
    start: Option<String>,
    min: Option<String>,
    max: Option<String>,
    derivative: Option<usize>,
}

struct Unknown {
    line: usize,
    index: usize,
    dependencies: Option<Vec<usize>>,
}

fn attributes(file: &Path, line: usize, e: &BytesStart) -> BTreeMap<String, String> {
    let mut map = BTreeMap::new();
    for attr in e.attributes() {
        let attr = attr.unwrap_or_else(|err| fail(file, line, &format!("bad attribute: {err}")));
        let key: &str = attr.key.as_ref();
        let key = key.to_string();
        let value = attr
            .normalized_value(XmlVersion::Implicit1_0)
            .unwrap_or_else(|err| fail(file, line, &format!("bad value of {key}: {err}")))
            .into_owned();
        map.insert(key, value);
    }
    map
}

fn parse(file: &Path, text: &str) -> ModelDescription {
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut md = ModelDescription::default();
    let mut stack: Vec<String> = Vec::new();
    let mut current_enum: Option<String> = None;
    loop {
        let position = reader.buffer_position() as usize;
        let line = 1 + text[..position.min(text.len())].matches('\n').count();
        let event = reader
            .read_event()
            .unwrap_or_else(|e| fail(file, line, &format!("malformed XML: {e}")));
        let (element, is_empty) = match &event {
            Event::Start(e) => (e.clone(), false),
            Event::Empty(e) => (e.clone(), true),
            Event::End(_) => {
                stack.pop();
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let qname = element.name();
        let name: &str = qname.as_ref();
        let name = name.to_string();
        let attrs = attributes(file, line, &element);
        let get = |key: &str| attrs.get(key).cloned();
        let parent = stack.last().map(String::as_str).unwrap_or("");
        match (parent, name.as_str()) {
            ("", "fmiModelDescription") => {
                if get("fmiVersion").as_deref() != Some("2.0") {
                    fail(file, line, "fmiVersion must be \"2.0\"");
                }
                md.model_name = get("modelName").unwrap_or_default();
                md.guid = get("guid")
                    .unwrap_or_else(|| fail(file, line, "fmiModelDescription has no guid"));
                md.description = get("description").unwrap_or_default();
            }
            ("fmiModelDescription", "ModelExchange" | "CoSimulation") => {
                let id = get("modelIdentifier")
                    .unwrap_or_else(|| fail(file, line, &format!("{name} has no modelIdentifier")));
                if !md.identifier.is_empty() && md.identifier != id {
                    fail(
                        file,
                        line,
                        "ModelExchange and CoSimulation modelIdentifiers differ",
                    );
                }
                md.identifier = id;
                if name == "ModelExchange" {
                    md.model_exchange = true;
                } else {
                    md.co_simulation = true;
                }
            }
            ("UnitDefinitions", "Unit") => {
                md.units.insert(get("name").unwrap_or_default());
            }
            ("SimpleType", "Enumeration") => {
                let type_name = current_enum.clone().unwrap_or_default();
                md.enumerations.entry(type_name).or_default();
            }
            ("Enumeration", "Item") => {
                let type_name = current_enum.clone().unwrap_or_default();
                let value = get("value")
                    .and_then(|v| v.parse::<i64>().ok())
                    .unwrap_or_else(|| fail(file, line, "Item needs an integer value"));
                md.enumerations.entry(type_name).or_default().push((
                    get("name").unwrap_or_default(),
                    value,
                    get("description").unwrap_or_default(),
                ));
            }
            ("TypeDefinitions", "SimpleType") => {
                current_enum = get("name");
            }
            ("LogCategories", "Category") => {
                md.log_categories.push(get("name").unwrap_or_default());
            }
            ("ModelVariables", "ScalarVariable") => {
                let vr = get("valueReference")
                    .and_then(|v| v.parse::<i64>().ok())
                    .unwrap_or_else(|| fail(file, line, "ScalarVariable needs a valueReference"));
                md.variables.push(Variable {
                    line,
                    name: get("name").unwrap_or_default(),
                    value_reference: vr,
                    causality: get("causality").unwrap_or_else(|| "local".into()),
                    variability: get("variability").unwrap_or_else(|| "continuous".into()),
                    initial: get("initial"),
                    description: get("description").unwrap_or_default(),
                    ..Variable::default()
                });
            }
            (
                "ScalarVariable",
                kind @ ("Real" | "Integer" | "Boolean" | "String" | "Enumeration"),
            ) => {
                let v = md
                    .variables
                    .last_mut()
                    .unwrap_or_else(|| fail(file, line, "type element outside a variable"));
                v.kind = kind.to_string();
                v.declared_type = get("declaredType").unwrap_or_default();
                v.unit = get("unit").unwrap_or_default();
                v.start = get("start");
                v.min = get("min");
                v.max = get("max");
                v.derivative = get("derivative").map(|d| {
                    d.parse()
                        .unwrap_or_else(|_| fail(file, line, "derivative must be an index"))
                });
            }
            ("Outputs" | "Derivatives" | "InitialUnknowns", "Unknown") => {
                let index = get("index")
                    .and_then(|v| v.parse().ok())
                    .unwrap_or_else(|| fail(file, line, "Unknown needs an integer index"));
                let dependencies = get("dependencies").map(|d| {
                    d.split_whitespace()
                        .map(|x| {
                            x.parse().unwrap_or_else(|_| {
                                fail(file, line, &format!("dependency {x:?} is not an index"))
                            })
                        })
                        .collect()
                });
                let unknown = Unknown {
                    line,
                    index,
                    dependencies,
                };
                match parent {
                    "Outputs" => md.outputs.push(unknown),
                    "Derivatives" => md.derivatives.push(unknown),
                    _ => md.initial_unknowns.push(unknown),
                }
            }
            _ => {}
        }
        if !is_empty {
            stack.push(name);
        }
    }
    if md.identifier.is_empty() {
        fail(
            file,
            0,
            "neither ModelExchange nor CoSimulation is declared",
        );
    }
    md
}

/// The FMI 2.0 default of `initial` (section 2.2.7, table of causality x variability).
fn effective_initial(v: &Variable) -> Option<String> {
    if v.initial.is_some() {
        return v.initial.clone();
    }
    let default = match (v.causality.as_str(), v.variability.as_str()) {
        ("parameter", _) | (_, "constant") => "exact",
        ("input" | "independent", _) => return None,
        _ => "calculated",
    };
    Some(default.to_string())
}

fn check(file: &Path, md: &ModelDescription) {
    let stem = file.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    if stem != md.identifier {
        fail(
            file,
            0,
            &format!("the file must be named {}.xml", md.identifier),
        );
    }
    if !md.guid.starts_with('{') || !md.guid.ends_with('}') {
        fail(file, 0, "the guid must be written {xxxxxxxx-...}");
    }
    let mut names = BTreeSet::new();
    for (position, v) in md.variables.iter().enumerate() {
        let at = |message: String| -> ! {
            fail(file, v.line, &format!("variable {:?}: {message}", v.name))
        };
        if v.name.is_empty() {
            at("has no name".into());
        }
        if !names.insert(v.name.clone()) {
            at("the name is not unique".into());
        }
        if v.value_reference != position as i64 {
            at(format!(
                "valueReference must be {position} (index - 1: variables are numbered in order)"
            ));
        }
        if v.kind.is_empty() {
            at("has no type element".into());
        }
        if v.kind == "Enumeration" && !md.enumerations.contains_key(&v.declared_type) {
            at(format!("unknown enumeration type {:?}", v.declared_type));
        }
        if v.kind == "Real" && v.unit.is_empty() {
            at("every Real needs a unit".into());
        }
        if !v.unit.is_empty() && !md.units.contains(&v.unit) {
            at(format!("unit {:?} is not in UnitDefinitions", v.unit));
        }
        let initial = effective_initial(v);
        let needs_start =
            matches!(initial.as_deref(), Some("exact" | "approx")) || v.causality == "input";
        if needs_start && v.start.is_none() {
            at("needs a start value".into());
        }
        if initial.as_deref() == Some("calculated") && v.start.is_some() {
            at("initial=\"calculated\" must not have a start value".into());
        }
        if let Some(d) = v.derivative {
            let state = md
                .variables
                .get(d.wrapping_sub(1))
                .unwrap_or_else(|| at(format!("derivative index {d} does not exist")));
            if state.kind != "Real" {
                at("derivative must point to a Real".into());
            }
        }
        if let Some(start) = &v.start {
            check_start(md, v, start).unwrap_or_else(|m| at(m));
        }
    }
    check_model_structure(file, md);
}

fn check_start(md: &ModelDescription, v: &Variable, start: &str) -> Result<(), String> {
    match v.kind.as_str() {
        "Real" => {
            let s: f64 = start
                .parse()
                .map_err(|_| format!("start {start:?} is not a number"))?;
            let min = v
                .min
                .as_deref()
                .map_or(Ok(f64::NEG_INFINITY), str::parse::<f64>);
            let max = v
                .max
                .as_deref()
                .map_or(Ok(f64::INFINITY), str::parse::<f64>);
            let (min, max) = (min.map_err(|_| "bad min")?, max.map_err(|_| "bad max")?);
            if !(min..=max).contains(&s) {
                return Err(format!("start {s} lies outside [{min}, {max}]"));
            }
        }
        "Integer" => {
            start
                .parse::<i32>()
                .map_err(|_| format!("start {start:?} is not an integer"))?;
        }
        "Enumeration" => {
            let s: i64 = start
                .parse()
                .map_err(|_| format!("start {start:?} is not an integer"))?;
            if !md.enumerations[&v.declared_type]
                .iter()
                .any(|(_, value, _)| *value == s)
            {
                return Err(format!("start {s} is not an item of {}", v.declared_type));
            }
        }
        "Boolean" if !matches!(start, "true" | "false" | "1" | "0") => {
            return Err(format!("start {start:?} is not a Boolean"));
        }
        _ => {}
    }
    Ok(())
}

fn check_model_structure(file: &Path, md: &ModelDescription) {
    let n = md.variables.len();
    let var = |u: &Unknown| -> &Variable {
        md.variables
            .get(u.index.wrapping_sub(1))
            .unwrap_or_else(|| fail(file, u.line, &format!("index {} does not exist", u.index)))
    };
    let state_indices: BTreeSet<usize> = md
        .derivatives
        .iter()
        .map(|u| {
            var(u).derivative.unwrap_or_else(|| {
                fail(file, u.line, "a Derivatives entry needs derivative=\"...\"")
            })
        })
        .collect();
    let is_input = |i: usize| md.variables[i - 1].causality == "input";
    let is_state = |i: usize| state_indices.contains(&i);
    let is_initial_known = |i: usize| {
        let v = &md.variables[i - 1];
        v.causality == "input" || effective_initial(v).as_deref() == Some("exact")
    };
    let check_deps = |u: &Unknown, allowed: &dyn Fn(usize) -> bool, what: &str| {
        for &d in u.dependencies.iter().flatten() {
            if d == 0 || d > n {
                fail(file, u.line, &format!("dependency {d} does not exist"));
            }
            if !allowed(d) {
                fail(
                    file,
                    u.line,
                    &format!(
                        "dependency {d} ({}) is not {what}",
                        md.variables[d - 1].name
                    ),
                );
            }
        }
    };
    let outputs: BTreeSet<usize> = md.outputs.iter().map(|u| u.index).collect();
    let expected_outputs: BTreeSet<usize> = (1..=n)
        .filter(|&i| md.variables[i - 1].causality == "output")
        .collect();
    if outputs != expected_outputs || outputs.len() != md.outputs.len() {
        fail(
            file,
            0,
            "ModelStructure/Outputs must list each output exactly once",
        );
    }
    for u in &md.outputs {
        var(u);
        check_deps(u, &|d| is_input(d) || is_state(d), "an input or a state");
    }
    for u in &md.derivatives {
        check_deps(u, &|d| is_input(d) || is_state(d), "an input or a state");
    }
    let mut expected_initial = BTreeSet::new();
    for (position, v) in md.variables.iter().enumerate() {
        let calculated = matches!(
            effective_initial(v).as_deref(),
            Some("approx" | "calculated")
        );
        if (v.causality == "output" && calculated) || v.causality == "calculatedParameter" {
            expected_initial.insert(position + 1);
        }
    }
    for u in &md.derivatives {
        let derivative = u.index;
        let state = var(u).derivative.unwrap_or(0);
        for i in [state, derivative] {
            let calculated = matches!(
                effective_initial(&md.variables[i - 1]).as_deref(),
                Some("approx" | "calculated")
            );
            if calculated {
                expected_initial.insert(i);
            }
        }
    }
    let initial: BTreeSet<usize> = md.initial_unknowns.iter().map(|u| u.index).collect();
    if initial != expected_initial {
        fail(
            file,
            0,
            &format!(
                "ModelStructure/InitialUnknowns must be exactly the indices {expected_initial:?}"
            ),
        );
    }
    for u in &md.initial_unknowns {
        check_deps(
            u,
            &is_initial_known,
            "an input or a variable with initial=\"exact\"",
        );
    }
}

fn constant_name(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        match c {
            'a'..='z' | 'A'..='Z' | '0'..='9' => out.push(c.to_ascii_uppercase()),
            ')' => {}
            _ => {
                if !out.ends_with('_') {
                    out.push('_');
                }
            }
        }
    }
    out.trim_matches('_').to_string()
}

fn rust_f64(value: &str) -> String {
    let v: f64 = value.parse().unwrap_or(f64::NAN);
    if v.is_infinite() {
        return if v > 0.0 {
            "f64::INFINITY"
        } else {
            "f64::NEG_INFINITY"
        }
        .into();
    }
    format!("{v:?}")
}

fn camel(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
        .unwrap_or_default()
}

fn generate(file: &Path, md: &ModelDescription) -> String {
    let mut code = String::new();
    let w = &mut code;
    let _ = writeln!(
        w,
        "// Generated by build.rs from {}. Do not edit.",
        file.display()
    );
    let _ = writeln!(w, "use crate::fmi::variables::*;");
    let _ = writeln!(w, "pub const MODEL_IDENTIFIER: &str = {:?};", md.identifier);
    let _ = writeln!(w, "pub const MODEL_NAME: &str = {:?};", md.model_name);
    let _ = writeln!(w, "pub const GUID: &str = {:?};", md.guid);
    let _ = writeln!(
        w,
        "pub const XML: &str = include_str!({:?});",
        file.display().to_string()
    );
    let _ = writeln!(
        w,
        "pub const NUMBER_OF_STATES: usize = {};",
        md.derivatives.len()
    );
    let _ = writeln!(w, "/// Value references.");
    let _ = writeln!(w, "pub mod vr {{");
    for v in &md.variables {
        let _ = writeln!(
            w,
            "    pub const {}: u32 = {};",
            constant_name(&v.name),
            v.value_reference
        );
    }
    let _ = writeln!(w, "}}");
    let _ = writeln!(w, "/// Start values from the XML.");
    let _ = writeln!(w, "#[allow(dead_code)]");
    let _ = writeln!(w, "pub mod start {{");
    for v in &md.variables {
        let Some(s) = &v.start else { continue };
        let (ty, value) = match v.kind.as_str() {
            "Real" => ("f64", rust_f64(s)),
            "Integer" | "Enumeration" => ("i32", s.clone()),
            "Boolean" => ("bool", (s == "true" || s == "1").to_string()),
            _ => ("&str", format!("{s:?}")),
        };
        let _ = writeln!(
            w,
            "    pub const {}: {ty} = {value};",
            constant_name(&v.name)
        );
    }
    let _ = writeln!(w, "}}");
    for (type_name, items) in &md.enumerations {
        let _ = writeln!(
            w,
            "pub static ENUM_{}: [EnumItem; {}] = [",
            constant_name(type_name),
            items.len()
        );
        for (name, value, description) in items {
            let _ = writeln!(
                w,
                "    EnumItem {{ name: {name:?}, value: {value}, description: {description:?} }},"
            );
        }
        let _ = writeln!(w, "];");
    }
    let states: Vec<String> = md
        .derivatives
        .iter()
        .map(|u| (md.variables[u.index - 1].derivative.unwrap_or(1) - 1).to_string())
        .collect();
    let derivatives: Vec<String> = md
        .derivatives
        .iter()
        .map(|u| (u.index - 1).to_string())
        .collect();
    let _ = writeln!(
        w,
        "pub static STATE_VRS: [u32; {}] = [{}];",
        states.len(),
        states.join(", ")
    );
    let _ = writeln!(
        w,
        "pub static DERIVATIVE_VRS: [u32; {}] = [{}];",
        derivatives.len(),
        derivatives.join(", ")
    );
    let _ = writeln!(
        w,
        "pub static VARIABLES: [VariableInfo; {}] = [",
        md.variables.len()
    );
    for v in &md.variables {
        let kind = camel(&v.kind);
        let start = match (&v.start, v.kind.as_str()) {
            (None, _) => "Start::None".to_string(),
            (Some(s), "Real") => format!("Start::Real({})", rust_f64(s)),
            (Some(s), "Integer" | "Enumeration") => format!("Start::Integer({s})"),
            (Some(s), "Boolean") => format!("Start::Boolean({})", s == "true" || s == "1"),
            (Some(s), _) => format!("Start::String({s:?})"),
        };
        let (min, max) = match v.kind.as_str() {
            "Enumeration" => {
                let items = &md.enumerations[&v.declared_type];
                let lo = items.iter().map(|i| i.1).min().unwrap_or(0);
                let hi = items.iter().map(|i| i.1).max().unwrap_or(0);
                (
                    v.min.clone().unwrap_or(lo.to_string()),
                    v.max.clone().unwrap_or(hi.to_string()),
                )
            }
            _ => (
                v.min.clone().unwrap_or("-inf".into()),
                v.max.clone().unwrap_or("inf".into()),
            ),
        };
        let items = if v.kind == "Enumeration" {
            format!("&ENUM_{}", constant_name(&v.declared_type))
        } else {
            "&[]".to_string()
        };
        let _ = writeln!(
            w,
            "    VariableInfo {{ name: {:?}, value_reference: {}, kind: Kind::{kind}, causality: Causality::{}, variability: Variability::{}, initial: Initial::{}, start: {start}, min: {}, max: {}, unit: {:?}, declared_type: {:?}, description: {:?}, items: {items} }},",
            v.name,
            v.value_reference,
            camel(&v.causality),
            camel(&v.variability),
            effective_initial(v).map_or("None".into(), |i| camel(&i)),
            rust_f64(&min),
            rust_f64(&max),
            v.unit,
            v.declared_type,
            v.description,
        );
    }
    let _ = writeln!(w, "];");
    let categories: Vec<String> = md.log_categories.iter().map(|c| format!("{c:?}")).collect();
    let _ = writeln!(
        w,
        "pub static LOG_CATEGORIES: [&str; {}] = [{}];",
        categories.len(),
        categories.join(", ")
    );
    let _ = writeln!(
        w,
        "pub static DESCRIPTION: ModelDescription = ModelDescription {{ identifier: MODEL_IDENTIFIER, model_name: MODEL_NAME, guid: GUID, description: {:?}, xml: XML, model_exchange: {}, co_simulation: {}, variables: &VARIABLES, states: &STATE_VRS, derivatives: &DERIVATIVE_VRS, log_categories: &LOG_CATEGORIES }};",
        md.description, md.model_exchange, md.co_simulation
    );
    code
}
