//! Build-time generation of the whole-car FMU `SbwVehicle` from the files that define the car
//! once: `modelDescription/SbwVehicle.ssd` (the components, their stepping order and every
//! connection), the five components' `modelDescription/*.xml` (their variables with units,
//! ranges and descriptions) and `modelDescription/SbwVehicle.ties` (which parameters follow
//! which). Writes
//!
//! - `$OUT_DIR/SbwVehicle.xml`, the composite's FMI 2.0 model description: every parameter of
//!   every component as `component.parameter`, every output as `component.output` (an
//!   `output`, or `local` for the internal signals of `LOCAL_SIGNALS`), the
//!   components' unconnected inputs (the road friction) under their own names, and the
//!   macro step; `build.rs` then checks it and generates `SbwVehicle.rs` like the others;
//! - `$OUT_DIR/SbwVehicle_wiring.rs`, the coupling as Rust tables (parts, connections in
//!   stepping order, where each composite variable lives) and the ties as straight-line code.
//!
//! A connection to a variable that does not exist, an input connected twice or not at all,
//! or a tie naming an unknown parameter stops the build with a message naming the file.

/// Stops the build with a message naming the file and the line (0: the whole file).
fn fail(file: &Path, line: usize, message: &str) -> ! {
    let at = if line > 0 {
        format!(" line {line}")
    } else {
        String::new()
    };
    panic!("\n\nerror in {}{at}: {message}\n", file.display());
}

/// A component's model description, read by the code generator.
fn parse(file: &Path, text: &str) -> ModelDescription {
    sbw4ws_codegen::description::parse(text).unwrap_or_else(|e| fail(file, e.line, &e.message))
}

/// The element name of a variable's type: `Real`, `Integer`, ...
fn kind_name(v: &Variable) -> String {
    v.kind.map_or_else(String::new, |k| format!("{k:?}"))
}

fn is_real(v: &Variable) -> bool {
    v.kind == Some(Kind::Real)
}

use sbw4ws_codegen::description::{Description as ModelDescription, Variable};
use sbw4ws_codegen::vocabulary::{Causality, Kind};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The model identifier of the composite.
const IDENTIFIER: &str = "SbwVehicle";

/// The start values that make the composite's default experiment the README's lane change
/// (`sbw4ws_sim.scenarios.Scenario()`): ISO 3888-1 at 60 km/h on dry asphalt (Table 4.3:
/// mu 0.55-0.80, the middle 0.675), SteerByWire with LQG, HoriuchiGuard, preview 0.7 s.
fn scenario_starts() -> Vec<(&'static str, String)> {
    let speed = format!("{:?}", 60.0_f64 / 3.6);
    let mut starts = vec![
        ("driver.maneuver", "4".to_string()),
        ("driver.v_target", speed.clone()),
        ("driver.preview_time", "0.7".to_string()),
        ("sbw.architecture", "2".to_string()),
        ("fourws.mode", "3".to_string()),
        ("vehicle.vx0", speed),
    ];
    for wheel in ["mu_fl", "mu_fr", "mu_rl", "mu_rr"] {
        starts.push((wheel, "0.675".to_string()));
    }
    starts
}

/// The components' outputs the whole car declares `local` (FMI 2.0 section 2.2.7) instead of
/// `output`: the signals inside the controllers (the LQG's noisy measurements and its
/// estimates, the driver's road-wheel and speed references and wheel-torque commands, the 4WS
/// law's rear angle before its guard) and the states of the steering chain and the wheels
/// that no lane-change study plots (column and actuator speeds, motor currents, wheel spins).
/// They keep their values and names, so fmpy's `output=` and any tool's variable browser
/// read them; the outputs are what a user plots: the car's motion and tyres, the steering
/// chain's angles, torques and voltages, the guard flags, the driver's lateral error and cone
/// flag.
const LOCAL_SIGNALS: [&str; 23] = [
    "driver.T_fl",
    "driver.T_fr",
    "driver.T_rl",
    "driver.T_rr",
    "driver.delta_target",
    "driver.v_ref",
    "lqg.theta1_meas",
    "lqg.theta2_meas",
    "lqg.theta1_hat",
    "lqg.omega1_hat",
    "lqg.theta2_hat",
    "lqg.omega2_hat",
    "lqg.T_hum_hat",
    "lqg.T_ext_hat",
    "sbw.omega1",
    "sbw.omega2",
    "sbw.i1",
    "sbw.i2",
    "fourws.delta_r_cmd",
    "vehicle.omega_fl",
    "vehicle.omega_fr",
    "vehicle.omega_rl",
    "vehicle.omega_rr",
];

/// One component of the SSD and its model description.
struct Component {
    name: String,
    identifier: String,
    md: ModelDescription,
    /// The raw `<ScalarVariable .../>` elements, in the order of `md.variables`.
    raw: Vec<String>,
}

struct Connection {
    line: usize,
    from: (String, String),
    to: (String, String),
}

/// An expression of the ties file.
enum Expr {
    Number(String),
    Name(String, String),
    Neg(Box<Expr>),
    Binary(Box<Expr>, char, Box<Expr>),
    Min(Vec<Expr>),
}

struct Tie {
    line: usize,
    follower: (String, String),
    /// The expression as written.
    text: String,
    expr: Expr,
}

/// Generates both files and returns the path of the composite's XML.
pub fn generate(dir: &Path, out: &Path) -> PathBuf {
    let ssd_path = dir.join(format!("{IDENTIFIER}.ssd"));
    let ties_path = dir.join(format!("{IDENTIFIER}.ties"));
    println!("cargo:rerun-if-changed={}", ssd_path.display());
    println!("cargo:rerun-if-changed={}", ties_path.display());
    let ssd_text = read(&ssd_path);
    let (system_description, names, connections) = read_ssd(&ssd_path, &ssd_text);
    let components: Vec<Component> = names
        .into_iter()
        .map(|(name, identifier)| {
            let file = dir.join(format!("{identifier}.xml"));
            let text = read(&file);
            let md = parse(&file, &text);
            let raw = raw_elements(&text, "<ScalarVariable", "</ScalarVariable>");
            if raw.len() != md.variables.len() {
                fail(&file, 0, "cannot split the ScalarVariable elements");
            }
            Component {
                name,
                identifier,
                md,
                raw,
            }
        })
        .collect();
    let ties_text = read(&ties_path);
    let ties = read_ties(&ties_path, &ties_text);
    let wiring = Wiring::new(&ssd_path, &ties_path, &components, &connections, &ties);
    let guid = guid(&[
        ssd_text.as_str(),
        ties_text.as_str(),
        &components
            .iter()
            .map(|c| c.md.guid.as_str())
            .collect::<String>(),
    ]);
    let xml = wiring.xml(dir, &components, &system_description, &guid);
    let xml_path = out.join(format!("{IDENTIFIER}.xml"));
    write(&xml_path, &xml);
    write(
        &out.join(format!("{IDENTIFIER}_wiring.rs")),
        &wiring.rust(&components, &ties),
    );
    xml_path
}

fn read(path: &Path) -> String {
    println!("cargo:rerun-if-changed={}", path.display());
    std::fs::read_to_string(path).unwrap_or_else(|e| fail(path, 0, &format!("cannot read: {e}")))
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| fail(path, 0, &format!("cannot write: {e}")));
}

/// A GUID from an FNV-1a hash of the inputs: it changes exactly when they do.
fn guid(parts: &[&str]) -> String {
    let hash = |seed: u64| {
        parts.iter().flat_map(|p| p.bytes()).fold(seed, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        })
    };
    let (a, b) = (hash(0xcbf2_9ce4_8422_2325), hash(0x8422_2325_cbf2_9ce4));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// Every `start ... end` element of `text`, in order.
fn raw_elements(text: &str, start: &str, end: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find(start) {
        let tail = &rest[i..];
        let close = tail.find('>').unwrap_or(tail.len());
        let length = if tail[..close].ends_with('/') {
            close + 1
        } else {
            tail.find(end).map_or(tail.len(), |j| j + end.len())
        };
        found.push(tail[..length].to_string());
        rest = &tail[length..];
    }
    found
}

/// The value of attribute `key` in the first tag of `element`.
fn attribute<'a>(element: &'a str, key: &str) -> Option<&'a str> {
    let pattern = format!(" {key}=\"");
    let i = element.find(&pattern)? + pattern.len();
    element[i..].split('"').next()
}

/// `element` with attribute `key` of its first tag named `tag` set to `value` (added if absent).
fn with_attribute(element: &str, tag: &str, key: &str, value: &str) -> String {
    let Some(t) = element.find(&format!("<{tag}")) else {
        return element.to_string();
    };
    let close = t + element[t..].find('>').unwrap_or(0);
    let escaped = escape(value);
    let pattern = format!(" {key}=\"");
    match element[t..close].find(&pattern) {
        Some(i) => {
            let from = t + i + pattern.len();
            let to = from + element[from..].find('"').unwrap_or(0);
            format!("{}{escaped}{}", &element[..from], &element[to..])
        }
        None => {
            let at = if element[..close].ends_with('/') {
                close - 1
            } else {
                close
            };
            format!("{} {key}=\"{escaped}\"{}", &element[..at], &element[at..])
        }
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

type Ssd = (String, Vec<(String, String)>, Vec<Connection>);

/// The system's description, its components (name, model identifier) in element order,
/// and its connections.
fn read_ssd(file: &Path, text: &str) -> Ssd {
    let line_of = |element: &str| {
        let at = text.find(element).unwrap_or(0);
        1 + text[..at].matches('\n').count()
    };
    let get = |element: &str, key: &str| -> String {
        attribute(element, key)
            .map(str::to_string)
            .unwrap_or_else(|| fail(file, line_of(element), &format!("missing attribute {key}")))
    };
    let description = raw_elements(text, "<ssd:System ", "</ssd:System>")
        .first()
        .and_then(|e| attribute(e, "description").map(str::to_string))
        .unwrap_or_default();
    let components = raw_elements(text, "<ssd:Component ", "</ssd:Component>")
        .iter()
        .map(|e| {
            let source = get(e, "source");
            let identifier = Path::new(&source)
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or_else(|| fail(file, line_of(e), "a component's source names no FMU"))
                .to_string();
            (get(e, "name"), identifier)
        })
        .collect();
    let connections = raw_elements(text, "<ssd:Connection ", "</ssd:Connection>")
        .iter()
        .map(|e| Connection {
            line: line_of(e),
            from: (get(e, "startElement"), get(e, "startConnector")),
            to: (get(e, "endElement"), get(e, "endConnector")),
        })
        .collect();
    (description, components, connections)
}

fn read_ties(file: &Path, text: &str) -> Vec<Tie> {
    let mut ties = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line_no = n + 1;
        let code = line.split('#').next().unwrap_or("").trim();
        if code.is_empty() {
            continue;
        }
        let at = |message: &str| -> ! { fail(file, line_no, message) };
        let (follower, expression) = code
            .split_once('=')
            .unwrap_or_else(|| at("a tie is `component.parameter = expression`"));
        let follower = split_name(follower.trim()).unwrap_or_else(|| {
            at(&format!(
                "{:?} is not `component.parameter`",
                follower.trim()
            ))
        });
        let tokens = tokenize(expression).unwrap_or_else(|m| at(&m));
        let mut parser = Parser { tokens, at: 0 };
        let expr = parser.expression().unwrap_or_else(|m| at(&m));
        if parser.at != parser.tokens.len() {
            at(&format!(
                "unexpected {:?} after the expression",
                parser.tokens[parser.at]
            ));
        }
        ties.push(Tie {
            line: line_no,
            follower,
            text: expression.trim().to_string(),
            expr,
        });
    }
    ties
}

fn split_name(text: &str) -> Option<(String, String)> {
    let (component, parameter) = text.split_once('.')?;
    let ok = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    (ok(component) && ok(parameter)).then(|| (component.to_string(), parameter.to_string()))
}

fn tokenize(text: &str) -> Result<Vec<String>, String> {
    let mut tokens = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if "+-*/(),".contains(c) {
            tokens.push(c.to_string());
            i += 1;
        } else if c.is_ascii_alphanumeric() || c == '_' || c == '.' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || "_.".contains(chars[i])) {
                let exponent = i + 1 < chars.len()
                    && "eE".contains(chars[i])
                    && "+-".contains(chars[i + 1])
                    && chars[start].is_ascii_digit();
                i += if exponent { 2 } else { 1 };
            }
            tokens.push(chars[start..i].iter().collect());
        } else {
            return Err(format!("unexpected character {c:?}"));
        }
    }
    Ok(tokens)
}

struct Parser {
    tokens: Vec<String>,
    at: usize,
}

impl Parser {
    fn peek(&self) -> Option<&str> {
        self.tokens.get(self.at).map(String::as_str)
    }

    fn next(&mut self) -> Result<String, String> {
        let token = self
            .tokens
            .get(self.at)
            .cloned()
            .ok_or("the expression ends too early")?;
        self.at += 1;
        Ok(token)
    }

    fn expect(&mut self, token: &str) -> Result<(), String> {
        let got = self.next()?;
        if got == token {
            Ok(())
        } else {
            Err(format!("expected {token:?}, found {got:?}"))
        }
    }

    fn expression(&mut self) -> Result<Expr, String> {
        let mut left = self.term()?;
        while let Some(op @ ("+" | "-")) = self.peek() {
            let op = op.chars().next().unwrap_or('+');
            self.at += 1;
            left = Expr::Binary(Box::new(left), op, Box::new(self.term()?));
        }
        Ok(left)
    }

    fn term(&mut self) -> Result<Expr, String> {
        let mut left = self.factor()?;
        while let Some(op @ ("*" | "/")) = self.peek() {
            let op = op.chars().next().unwrap_or('*');
            self.at += 1;
            left = Expr::Binary(Box::new(left), op, Box::new(self.factor()?));
        }
        Ok(left)
    }

    fn factor(&mut self) -> Result<Expr, String> {
        let token = self.next()?;
        match token.as_str() {
            "-" => Ok(Expr::Neg(Box::new(self.factor()?))),
            "(" => {
                let inner = self.expression()?;
                self.expect(")")?;
                Ok(inner)
            }
            "min" => {
                self.expect("(")?;
                let mut arguments = vec![self.expression()?];
                while self.peek() == Some(",") {
                    self.at += 1;
                    arguments.push(self.expression()?);
                }
                self.expect(")")?;
                Ok(Expr::Min(arguments))
            }
            t if t.starts_with(|c: char| c.is_ascii_digit()) => {
                let value: f64 = t.parse().map_err(|_| format!("{t:?} is not a number"))?;
                Ok(Expr::Number(format!("{value:?}")))
            }
            t => split_name(t)
                .map(|(c, p)| Expr::Name(c, p))
                .ok_or_else(|| format!("{t:?} is neither a number nor `component.parameter`")),
        }
    }
}

/// Where one composite variable lives, as Rust source of a `Route`.
struct CompositeVariable {
    xml: String,
    route: String,
}

/// The composite's variables and the coupling, checked.
struct Wiring {
    variables: Vec<CompositeVariable>,
    /// (from part, output vr, to part, input vr), grouped by `to` in stepping order.
    connections: Vec<(usize, usize, usize, usize)>,
    /// Composite value reference of each Real tie's follower, if it is a composite variable.
    follower_vr: BTreeMap<(usize, usize), usize>,
}

impl Wiring {
    fn new(
        ssd: &Path,
        ties_file: &Path,
        components: &[Component],
        connections: &[Connection],
        ties: &[Tie],
    ) -> Self {
        let part = |file: &Path, line: usize, name: &str| -> usize {
            components
                .iter()
                .position(|c| c.name == name)
                .unwrap_or_else(|| fail(file, line, &format!("no component {name:?} in the SSD")))
        };
        let variable = |file: &Path, line: usize, (c, v): &(String, String)| -> (usize, usize) {
            let p = part(file, line, c);
            let index = components[p]
                .md
                .variables
                .iter()
                .position(|x| &x.name == v)
                .unwrap_or_else(|| {
                    fail(
                        file,
                        line,
                        &format!("{} ({}) has no variable {v:?}", c, components[p].identifier),
                    )
                });
            (p, index)
        };
        let mut connected: BTreeSet<(usize, usize)> = BTreeSet::new();
        let mut wires = Vec::new();
        for c in connections {
            let (fp, fv) = variable(ssd, c.line, &c.from);
            let (tp, tv) = variable(ssd, c.line, &c.to);
            let (from, to) = (
                &components[fp].md.variables[fv],
                &components[tp].md.variables[tv],
            );
            if from.causality != Causality::Output || to.causality != Causality::Input {
                fail(
                    ssd,
                    c.line,
                    "a connection must lead from an output to an input",
                );
            }
            if !is_real(from) || !is_real(to) {
                fail(ssd, c.line, "only Real connections are supported");
            }
            if !connected.insert((tp, tv)) {
                fail(
                    ssd,
                    c.line,
                    &format!("{}.{} is connected twice", c.to.0, c.to.1),
                );
            }
            wires.push((fp, fv, tp, tv));
        }
        wires.sort_by_key(|w| w.2);

        let mut followers: BTreeMap<(usize, usize), usize> = BTreeMap::new();
        let mut sources: BTreeSet<(usize, usize)> = BTreeSet::new();
        for (k, tie) in ties.iter().enumerate() {
            let (p, v) = variable(ties_file, tie.line, &tie.follower);
            let follower = &components[p].md.variables[v];
            if !matches!(follower.causality, Causality::Parameter | Causality::Input) {
                fail(
                    ties_file,
                    tie.line,
                    "a follower must be a parameter or an input",
                );
            }
            if followers.insert((p, v), k).is_some() {
                fail(ties_file, tie.line, "the follower is tied twice");
            }
            let mut names = Vec::new();
            collect_names(&tie.expr, &mut names);
            for name in &names {
                let (sp, sv) = variable(ties_file, tie.line, name);
                let source = &components[sp].md.variables[sv];
                if is_real(source) != is_real(follower) {
                    fail(
                        ties_file,
                        tie.line,
                        "a tie must not mix Real and Integer values",
                    );
                }
                sources.insert((sp, sv));
            }
            if !is_real(follower) && !matches!(tie.expr, Expr::Name(..)) {
                fail(
                    ties_file,
                    tie.line,
                    "an Integer or Enumeration follower takes one name",
                );
            }
        }
        if let Some(&(p, v)) = sources.iter().find(|s| followers.contains_key(s)) {
            fail(
                ties_file,
                0,
                &format!(
                    "{}.{} both follows and is followed",
                    components[p].name, components[p].md.variables[v].name
                ),
            );
        }

        let mut variables = vec![CompositeVariable {
            xml: "<ScalarVariable name=\"macro_step\" valueReference=\"0\" causality=\"parameter\" variability=\"fixed\" description=\"macro step: the parts exchange their signals every macro step, in the SSD's order (Gauss-Seidel); the controllers sample at their own periods\"><Real unit=\"s\" start=\"0.001\" min=\"1e-5\" max=\"0.1\"/></ScalarVariable>".into(),
            route: "Route::Own".into(),
        }, CompositeVariable {
            xml: "<ScalarVariable name=\"max_substeps\" valueReference=\"0\" causality=\"parameter\" variability=\"tunable\" description=\"largest number of macro steps that one fmi2DoStep may take; a longer step is refused with fmi2Error before any work (like CVODE's mxstep)\"><Integer start=\"100000\" min=\"1\"/></ScalarVariable>".into(),
            route: "Route::Own".into(),
        }];
        let starts: BTreeMap<&str, String> = scenario_starts().into_iter().collect();
        let mut follower_vr = BTreeMap::new();
        let mut free_inputs = Vec::new();
        for (p, c) in components.iter().enumerate() {
            for (v, var) in c.md.variables.iter().enumerate() {
                let tied = followers.contains_key(&(p, v));
                match var.causality {
                    Causality::Parameter if tied && !is_real(var) => {}
                    Causality::Parameter => {
                        let name = format!("{}.{}", c.name, var.name);
                        let mut xml = renamed(&c.raw[v], &name);
                        if let Some(start) = starts.get(name.as_str()) {
                            xml = with_attribute(&xml, &kind_name(var), "start", start);
                        }
                        let route = if tied {
                            follower_vr.insert((p, v), variables.len());
                            xml = tied_parameter(&xml, var, &ties[followers[&(p, v)]]);
                            "Tied"
                        } else {
                            "Part"
                        };
                        let source = sources.contains(&(p, v));
                        variables.push(CompositeVariable {
                            xml,
                            route: format!(
                                "Route::{route} {{ part: {p}, vr: {}, source: {source} }}",
                                var.value_reference
                            ),
                        });
                    }
                    Causality::Input if !connected.contains(&(p, v)) && !tied => {
                        free_inputs.push((p, v))
                    }
                    _ => {}
                }
            }
        }
        for &(p, v) in &free_inputs {
            let var = &components[p].md.variables[v];
            let unique = free_inputs
                .iter()
                .filter(|&&(_, w)| components[p].md.variables[w].name == var.name)
                .count()
                == 1;
            let name = if unique {
                var.name.clone()
            } else {
                format!("{}.{}", components[p].name, var.name)
            };
            let mut xml = renamed(&components[p].raw[v], &name);
            if let Some(start) = starts.get(name.as_str()) {
                xml = with_attribute(&xml, &kind_name(var), "start", start);
            }
            variables.push(CompositeVariable {
                xml,
                route: format!(
                    "Route::Part {{ part: {p}, vr: {}, source: {} }}",
                    var.value_reference,
                    sources.contains(&(p, v))
                ),
            });
        }
        let mut locals = BTreeSet::new();
        for (p, c) in components.iter().enumerate() {
            for (v, var) in c.md.variables.iter().enumerate() {
                if var.causality == Causality::Output {
                    let name = format!("{}.{}", c.name, var.name);
                    let mut xml = renamed(&c.raw[v], &name);
                    if LOCAL_SIGNALS.contains(&name.as_str()) {
                        xml = with_attribute(&xml, "ScalarVariable", "causality", "local");
                        locals.insert(name);
                    }
                    variables.push(CompositeVariable {
                        xml,
                        route: format!(
                            "Route::Output {{ part: {p}, vr: {} }}",
                            var.value_reference
                        ),
                    });
                }
            }
        }
        if let Some(unknown) = LOCAL_SIGNALS.iter().find(|n| !locals.contains(**n)) {
            fail(
                Path::new(file!()),
                0,
                &format!("LOCAL_SIGNALS names {unknown:?}, which is no component's output"),
            );
        }
        for (k, v) in variables.iter_mut().enumerate() {
            v.xml = with_attribute(&v.xml, "ScalarVariable", "valueReference", &k.to_string());
        }
        let connections = wires;
        Self {
            variables,
            connections,
            follower_vr,
        }
    }

    fn xml(&self, dir: &Path, components: &[Component], description: &str, guid: &str) -> String {
        let mut units: BTreeMap<String, String> = BTreeMap::new();
        let mut types: BTreeMap<String, String> = BTreeMap::new();
        let mut categories = String::new();
        for c in components {
            let file = dir.join(format!("{}.xml", c.identifier));
            let text = read(&file);
            for unit in raw_elements(&text, "<Unit ", "</Unit>") {
                let name = attribute(&unit, "name").unwrap_or_default().to_string();
                let longest = units.get(&name).is_none_or(|u| u.len() < unit.len());
                if longest {
                    units.insert(name, unit);
                }
            }
            for simple in raw_elements(&text, "<SimpleType ", "</SimpleType>") {
                let name = attribute(&simple, "name").unwrap_or_default().to_string();
                match types.get(&name) {
                    Some(existing) if *existing != simple => fail(
                        &file,
                        0,
                        &format!("type {name:?} differs from another component's"),
                    ),
                    _ => {
                        types.insert(name, simple);
                    }
                }
            }
            if categories.is_empty() {
                categories = raw_elements(&text, "<LogCategories", "</LogCategories>")
                    .pop()
                    .unwrap_or_default();
            }
        }
        let mut x = String::new();
        let _ = writeln!(x, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
        let _ = writeln!(
            x,
            "<!-- Generated at build time from SbwVehicle.ssd, SbwVehicle.ties and the components' XMLs. -->"
        );
        let _ = writeln!(
            x,
            "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{IDENTIFIER}\" guid=\"{guid}\" description=\"{}\" author=\"sbw4ws developers\" version=\"0.1.0\" generationTool=\"sbw4ws\" variableNamingConvention=\"structured\" numberOfEventIndicators=\"0\">",
            escape(&format!(
                "the whole car: {description} ({}), coupled in-process",
                components
                    .iter()
                    .map(|c| format!("{} {}", c.name, c.identifier))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        );
        let _ = writeln!(
            x,
            "  <CoSimulation modelIdentifier=\"{IDENTIFIER}\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" canNotUseMemoryManagementFunctions=\"true\" providesDirectionalDerivative=\"false\"/>"
        );
        let _ = writeln!(x, "  <UnitDefinitions>");
        for unit in units.values() {
            let _ = writeln!(x, "    {unit}");
        }
        let _ = writeln!(x, "  </UnitDefinitions>");
        let _ = writeln!(x, "  <TypeDefinitions>");
        for simple in types.values() {
            let _ = writeln!(x, "    {simple}");
        }
        let _ = writeln!(x, "  </TypeDefinitions>");
        let _ = writeln!(x, "  {categories}");
        let _ = writeln!(
            x,
            "  <DefaultExperiment startTime=\"0\" stopTime=\"10\" stepSize=\"0.01\"/>"
        );
        let _ = writeln!(x, "  <ModelVariables>");
        for v in &self.variables {
            let _ = writeln!(x, "    {}", v.xml);
        }
        let _ = writeln!(x, "  </ModelVariables>");
        let _ = writeln!(x, "  <ModelStructure>");
        let _ = writeln!(x, "    <Outputs>");
        let outputs: Vec<usize> = (0..self.variables.len())
            .filter(|&k| attribute(&self.variables[k].xml, "causality") == Some("output"))
            .collect();
        for k in &outputs {
            let _ = writeln!(x, "      <Unknown index=\"{}\" dependencies=\"\"/>", k + 1);
        }
        let _ = writeln!(x, "    </Outputs>");
        let calculated: Vec<&usize> = outputs
            .iter()
            .filter(|&&k| {
                let xml = &self.variables[k].xml;
                matches!(attribute(xml, "initial"), Some("calculated" | "approx"))
                    || (attribute(xml, "initial").is_none() && !xml.contains(" start=\""))
            })
            .collect();
        if !calculated.is_empty() {
            let _ = writeln!(x, "    <InitialUnknowns>");
            for k in calculated {
                let _ = writeln!(x, "      <Unknown index=\"{}\"/>", k + 1);
            }
            let _ = writeln!(x, "    </InitialUnknowns>");
        }
        let _ = writeln!(x, "  </ModelStructure>");
        let _ = writeln!(x, "</fmiModelDescription>");
        x
    }

    fn rust(&self, components: &[Component], ties: &[Tie]) -> String {
        let mut r = String::new();
        let _ = writeln!(
            r,
            "// Generated by build.rs (build/sbw_vehicle.rs) from SbwVehicle.ssd, SbwVehicle.ties and the components' XMLs. Do not edit."
        );
        let _ = writeln!(
            r,
            "/// The parts in stepping order: (SSD component name, model identifier)."
        );
        let _ = writeln!(
            r,
            "pub const PARTS: [(&str, &str); {}] = [{}];",
            components.len(),
            components
                .iter()
                .map(|c| format!("({:?}, {:?})", c.name, c.identifier))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let _ = writeln!(
            r,
            "/// Every connection of the SSD, grouped by the part it feeds, in stepping order."
        );
        let _ = writeln!(
            r,
            "pub const CONNECTIONS: [Connection; {}] = [",
            self.connections.len()
        );
        for &(fp, fv, tp, tv) in &self.connections {
            let _ = writeln!(
                r,
                "    Connection {{ from: {fp}, output: {}, to: {tp}, input: {} }}, // {}.{} -> {}.{}",
                components[fp].md.variables[fv].value_reference,
                components[tp].md.variables[tv].value_reference,
                components[fp].name,
                components[fp].md.variables[fv].name,
                components[tp].name,
                components[tp].md.variables[tv].name,
            );
        }
        let _ = writeln!(r, "];");
        let ranges: Vec<String> = (0..components.len())
            .map(|p| {
                let first = self.connections.iter().position(|c| c.2 == p);
                let count = self.connections.iter().filter(|c| c.2 == p).count();
                let first = first.unwrap_or(0);
                format!("({first}, {})", first + count)
            })
            .collect();
        let _ = writeln!(
            r,
            "/// The connections into each part: `CONNECTIONS[first..end]`."
        );
        let _ = writeln!(
            r,
            "pub const INPUTS: [(usize, usize); {}] = [{}];",
            components.len(),
            ranges.join(", ")
        );
        let _ = writeln!(
            r,
            "/// Where each composite variable lives, by composite value reference."
        );
        let _ = writeln!(r, "pub const ROUTES: [Route; {}] = [", self.variables.len());
        for v in &self.variables {
            let _ = writeln!(r, "    {},", v.route);
        }
        let _ = writeln!(r, "];");
        let _ = writeln!(
            r,
            "/// Sets every follower of SbwVehicle.ties from its sources; a tied composite parameter that is not 0 overrides its tie."
        );
        let _ = writeln!(
            r,
            "pub fn apply_ties(parts: &mut [Box<dyn Submodel>], values: &ValueStore) {{"
        );
        for tie in ties {
            let index = |(c, v): &(String, String)| -> (usize, &Variable) {
                let p = components.iter().position(|x| &x.name == c).unwrap_or(0);
                let var = components[p]
                    .md
                    .variables
                    .iter()
                    .find(|x| &x.name == v)
                    .unwrap_or(&components[p].md.variables[0]);
                (p, var)
            };
            let (p, follower) = index(&tie.follower);
            let _ = writeln!(
                r,
                "    // {}.{} (SbwVehicle.ties line {})",
                tie.follower.0, tie.follower.1, tie.line
            );
            if !is_real(follower) {
                if let Expr::Name(c, v) = &tie.expr {
                    let (sp, source) = index(&(c.clone(), v.clone()));
                    let _ = writeln!(
                        r,
                        "    let value = parts[{sp}].get_integer({});\n    parts[{p}].set_integer({}, value);",
                        source.value_reference, follower.value_reference
                    );
                }
                continue;
            }
            let code = rust_expr(&tie.expr, &|c, v| {
                let (sp, source) = index(&(c.to_string(), v.to_string()));
                format!("parts[{sp}].get_real({})", source.value_reference)
            });
            let position = components[p]
                .md
                .variables
                .iter()
                .position(|x| x.name == follower.name)
                .unwrap_or(0);
            let composite = self
                .follower_vr
                .get(&(p, position))
                .map_or("None".to_string(), |k| format!("Some({k})"));
            let _ = writeln!(
                r,
                "    let value = {code};\n    follow(parts, values, {p}, {}, {composite}, value);",
                follower.value_reference
            );
        }
        let _ = writeln!(r, "}}");
        r
    }
}

fn collect_names(expr: &Expr, names: &mut Vec<(String, String)>) {
    match expr {
        Expr::Number(_) => {}
        Expr::Name(c, p) => names.push((c.clone(), p.clone())),
        Expr::Neg(e) => collect_names(e, names),
        Expr::Binary(a, _, b) => {
            collect_names(a, names);
            collect_names(b, names);
        }
        Expr::Min(args) => args.iter().for_each(|a| collect_names(a, names)),
    }
}

/// Rust source of `expr`, evaluated as Python evaluates it (left to right, IEEE doubles).
fn rust_expr(expr: &Expr, name: &dyn Fn(&str, &str) -> String) -> String {
    match expr {
        Expr::Number(n) => format!("{n}_f64"),
        Expr::Name(c, p) => name(c, p),
        Expr::Neg(e) => format!("(-{})", rust_expr(e, name)),
        Expr::Binary(a, op, b) => {
            format!("({} {op} {})", rust_expr(a, name), rust_expr(b, name))
        }
        Expr::Min(args) => {
            let mut code = rust_expr(&args[0], name);
            for a in &args[1..] {
                code = format!("python_min({code}, {})", rust_expr(a, name));
            }
            code
        }
    }
}

/// `raw` (a component's ScalarVariable) under the composite name `name`.
fn renamed(raw: &str, name: &str) -> String {
    with_attribute(raw, "ScalarVariable", "name", name)
}

/// A tied Real parameter: starts at 0 (follow), its range admits 0, its description says so.
fn tied_parameter(xml: &str, var: &Variable, tie: &Tie) -> String {
    let description = format!(
        "{} [0: follows {} (SbwVehicle.ties); any other value overrides]",
        var.description, tie.text
    );
    let mut xml = with_attribute(xml, "ScalarVariable", "description", &description);
    xml = with_attribute(&xml, "Real", "start", "0");
    let min_positive = var
        .min
        .as_deref()
        .and_then(|m| m.parse::<f64>().ok())
        .is_some_and(|m| m > 0.0);
    if min_positive {
        xml = with_attribute(&xml, "Real", "min", "0");
    }
    xml
}
