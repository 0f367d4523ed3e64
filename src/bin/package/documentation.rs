//! `documentation/index.html` of an FMU (FMI 2.0 section 2.3, the `documentation` folder):
//! the model page of `docs/fmu/<modelIdentifier>.html` (text and MathML equations), the sketch
//! of axes and sign conventions of `docs/fmu/axes.svg` (inline), the binaries with how each was
//! built and tested, and the variable table generated from the table the code uses. Every link
//! points inside the page or to a file of the FMU's `documentation` folder.

use crate::build_info::Binary;
use sbw4ws::fmi::variables::{Kind, ModelDescription, Start, VariableInfo};
use sbw4ws::fmus::Registration;

/// The sketch of the vehicle's axes and sign conventions, shared by every FMU's page.
const AXES: &str = include_str!("../../../docs/fmu/axes.svg");

const STYLE: &str = "body{font-family:sans-serif;max-width:72em;margin:2em auto;padding:0 1em}\
table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px;text-align:left;\
vertical-align:top}math{font-size:110%}.equations td{border:none;padding:4px 8px}\
figure{margin:1em 0}figcaption{font-size:90%}";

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

/// The allowed values as an interval: closed where the XML gives `min`/`max` (FMI bounds are
/// inclusive), open towards infinity where it gives none. Empty for Booleans and Strings.
pub fn range_text(v: &VariableInfo) -> String {
    if !matches!(v.kind, Kind::Real | Kind::Integer | Kind::Enumeration) {
        return String::new();
    }
    let low = if v.min.is_finite() {
        format!("[{}", v.min)
    } else {
        "(−∞".to_string()
    };
    let high = if v.max.is_finite() {
        format!("{}]", v.max)
    } else {
        "∞)".to_string()
    };
    format!("{low}, {high}")
}

/// The description, or a link to the first variable with the same one (a composite FMU
/// repeats its parts' descriptions: the page says each once).
fn description_cell(v: &VariableInfo, earlier: &[VariableInfo]) -> String {
    let first = earlier
        .iter()
        .find(|e| !v.description.is_empty() && e.description == v.description);
    let mut text = match first {
        Some(e) => format!(
            "as <a href=\"#var-{0}\"><code>{0}</code></a>",
            escape(e.name)
        ),
        None => escape(v.description),
    };
    if v.kind == Kind::Enumeration {
        text.push_str(&format!(
            " (type <a href=\"#type-{0}\">{0}</a>)",
            escape(v.declared_type)
        ));
    }
    text
}

fn variable_table(md: &ModelDescription) -> String {
    let mut rows = String::new();
    for (k, v) in md.variables.iter().enumerate() {
        rows.push_str(&format!(
            "<tr id=\"var-{}\"><td><code>{}</code></td><td>{}</td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            escape(v.name),
            v.value_reference,
            v.causality,
            v.variability,
            escape(v.unit),
            escape(v.display_unit),
            escape(&start_text(v)),
            escape(&range_text(v)),
            description_cell(v, &md.variables[..k])
        ));
    }
    format!(
        "<table>\n<tr><th>name</th><th>value reference</th><th>causality</th><th>variability</th><th>unit</th><th>display unit</th><th>start</th><th>range</th><th>description</th></tr>\n{rows}</table>\n"
    )
}

/// One table per enumeration type, listed once however many variables use it.
fn enumeration_types(md: &ModelDescription) -> String {
    let mut seen: Vec<&str> = Vec::new();
    let mut out = String::new();
    for v in md.variables.iter().filter(|v| v.kind == Kind::Enumeration) {
        if seen.contains(&v.declared_type) {
            continue;
        }
        seen.push(v.declared_type);
        let rows: String = v
            .items
            .iter()
            .map(|i| {
                format!(
                    "<tr><td>{}</td><td><code>{}</code></td><td>{}</td></tr>\n",
                    i.value,
                    escape(i.name),
                    escape(i.description)
                )
            })
            .collect();
        out.push_str(&format!(
            "<h3 id=\"type-{0}\">{0}</h3>\n<table>\n<tr><th>value</th><th>item</th><th>meaning</th></tr>\n{rows}</table>\n",
            escape(v.declared_type)
        ));
    }
    if out.is_empty() {
        out
    } else {
        format!("<h2 id=\"types\">Enumeration types</h2>\n{out}")
    }
}

fn binaries_table(identifier: &str, binaries: &[Binary]) -> String {
    let rows: String = binaries
        .iter()
        .map(|b| {
            format!(
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                escape(&b.platform.entry(identifier)),
                escape(&b.needs),
                escape(&b.built_with),
                escape(b.platform.tested())
            )
        })
        .collect();
    format!(
        "<h2 id=\"binaries\">Binaries</h2>\n<table>\n<tr><th>file</th><th>needs</th><th>built with</th><th>tested</th></tr>\n{rows}</table>\n<p>The same text: <a href=\"build-info.txt\">build-info.txt</a>.</p>\n"
    )
}

/// A list of links to every `<h2 id="...">` of `body`, in order.
fn contents(body: &str) -> String {
    let mut items = String::new();
    for part in body.split("<h2 id=\"").skip(1) {
        let Some((id, rest)) = part.split_once("\">") else {
            continue;
        };
        let title = rest.split("</h2>").next().unwrap_or(id);
        items.push_str(&format!("<li><a href=\"#{id}\">{title}</a></li>\n"));
    }
    format!("<nav>\n<ul>\n{items}</ul>\n</nav>\n")
}

/// The whole page.
pub fn page(registration: &Registration, binaries: &[Binary], date: Option<&str>) -> String {
    let md = registration.description;
    let interfaces = match (md.model_exchange, md.co_simulation) {
        (true, true) => "Model Exchange and Co-Simulation",
        (true, false) => "Model Exchange",
        _ => "Co-Simulation",
    };
    let generated = date.map_or(String::new(), |d| format!(", generated {d}"));
    let body = format!(
        "{fragment}\n<h2 id=\"axes\">Axes and sign conventions</h2>\n<figure>\n{axes}<figcaption>The car seen from above (ISO 8855): x forward, y left, z up; yaw rate, steer angles and sideslip positive counter-clockwise (to the left); roll positive right side down, pitch positive nose down. Wheels fl, fr, rl, rr.</figcaption>\n</figure>\n{binaries}<h2 id=\"variables\">Variables</h2>\n{table}{types}",
        fragment = registration.documentation.trim(),
        axes = AXES,
        binaries = binaries_table(md.identifier, binaries),
        table = variable_table(md),
        types = enumeration_types(md),
    );
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{id}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{id}</h1>\n<p>{description}.</p>\n<p>FMI 2.0, {interfaces}. GUID <code>{guid}</code>. Packaged by sbw4ws {version}{generated}.</p>\n{contents}{body}</body>\n</html>\n",
        id = escape(md.identifier),
        description = escape(md.description.trim_end_matches('.')),
        guid = escape(md.guid),
        version = env!("CARGO_PKG_VERSION"),
        contents = contents(&body),
    )
}
