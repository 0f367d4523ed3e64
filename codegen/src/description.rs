//! A model description read from its XML into typed Rust (FMI 2.0 section 2.2: the
//! `fmiModelDescription` element, `UnitDefinitions`, `TypeDefinitions`, `LogCategories`,
//! `ModelVariables` and `ModelStructure`). Only what the code generator and the rules need
//! is kept. An attribute the standard spells as an enumeration is read into the
//! [`vocabulary`](crate::vocabulary) enum, and a misspelt one is an error.

use crate::Error;
use crate::vocabulary::{Causality, Initial, Kind, Variability};
use quick_xml::XmlVersion;
use quick_xml::events::{BytesStart, Event};
use std::collections::{BTreeMap, BTreeSet};

/// One item of an enumeration type: name, value, description.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    pub name: String,
    pub value: i64,
    pub description: String,
}

/// One `ScalarVariable`; `min`, `max` and `start` as written (checked by the rules).
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub line: usize,
    pub name: String,
    pub value_reference: i64,
    pub causality: Causality,
    pub variability: Variability,
    /// As written; [`Variable::initial`] applies the default.
    pub initial_attribute: Option<Initial>,
    pub description: String,
    /// `None` until the type element is read.
    pub kind: Option<Kind>,
    pub declared_type: String,
    pub unit: String,
    pub start: Option<String>,
    pub min: Option<String>,
    pub max: Option<String>,
    /// 1-based index of the state this variable is the derivative of.
    pub derivative: Option<usize>,
}

impl Variable {
    /// `initial` with the standard's default applied.
    pub fn initial(&self) -> Initial {
        self.initial_attribute
            .unwrap_or_else(|| Initial::default_for(self.causality, self.variability))
    }
}

/// One `<Unknown>` of the model structure.
#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    pub line: usize,
    /// 1-based index into the variables.
    pub index: usize,
    pub dependencies: Option<Vec<usize>>,
}

/// Everything read from one XML.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Description {
    pub fmi_version: String,
    pub identifier: String,
    pub model_name: String,
    pub guid: String,
    pub description: String,
    pub model_exchange: bool,
    pub co_simulation: bool,
    pub units: BTreeSet<String>,
    pub enumerations: BTreeMap<String, Vec<Item>>,
    pub log_categories: Vec<String>,
    pub variables: Vec<Variable>,
    pub outputs: Vec<Unknown>,
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

fn attributes(line: usize, e: &BytesStart) -> Result<BTreeMap<String, String>, Error> {
    let mut map = BTreeMap::new();
    for attr in e.attributes() {
        let attr = attr.map_err(|err| Error::new(line, format!("bad attribute: {err}")))?;
        let key: &str = attr.key.as_ref();
        let key = key.to_string();
        let value = attr
            .normalized_value(XmlVersion::Implicit1_0)
            .map_err(|err| Error::new(line, format!("bad value of {key}: {err}")))?
            .into_owned();
        map.insert(key, value);
    }
    Ok(map)
}

/// Parses a number or says which attribute of which element is not one.
fn number<T: std::str::FromStr>(
    line: usize,
    value: Option<&String>,
    what: &str,
) -> Result<T, Error> {
    value
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| Error::new(line, format!("{what} needs an integer value")))
}

/// Reads `text`, an FMI 2.0 model description.
pub fn parse(text: &str) -> Result<Description, Error> {
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut md = Description::default();
    let mut stack: Vec<String> = Vec::new();
    let mut current_type: Option<String> = None;
    loop {
        let position = reader.buffer_position() as usize;
        let line = 1 + text[..position.min(text.len())].matches('\n').count();
        let event = reader
            .read_event()
            .map_err(|e| Error::new(line, format!("malformed XML: {e}")))?;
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
        let attrs = attributes(line, &element)?;
        let get = |key: &str| attrs.get(key).cloned();
        let parent = stack.last().map(String::as_str).unwrap_or("");
        match (parent, name.as_str()) {
            ("", "fmiModelDescription") => {
                md.fmi_version = get("fmiVersion").unwrap_or_default();
                md.model_name = get("modelName").unwrap_or_default();
                md.guid = get("guid")
                    .ok_or_else(|| Error::new(line, "fmiModelDescription has no guid"))?;
                md.description = get("description").unwrap_or_default();
            }
            ("fmiModelDescription", "ModelExchange" | "CoSimulation") => {
                let id = get("modelIdentifier")
                    .ok_or_else(|| Error::new(line, format!("{name} has no modelIdentifier")))?;
                if !md.identifier.is_empty() && md.identifier != id {
                    return Err(Error::new(
                        line,
                        "ModelExchange and CoSimulation modelIdentifiers differ",
                    ));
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
            ("TypeDefinitions", "SimpleType") => current_type = get("name"),
            ("SimpleType", "Enumeration") => {
                md.enumerations
                    .entry(current_type.clone().unwrap_or_default())
                    .or_default();
            }
            ("Enumeration", "Item") => {
                let value = number(line, attrs.get("value"), "Item")?;
                md.enumerations
                    .entry(current_type.clone().unwrap_or_default())
                    .or_default()
                    .push(Item {
                        name: get("name").unwrap_or_default(),
                        value,
                        description: get("description").unwrap_or_default(),
                    });
            }
            ("LogCategories", "Category") => {
                md.log_categories.push(get("name").unwrap_or_default());
            }
            ("ModelVariables", "ScalarVariable") => {
                md.variables.push(variable(line, &attrs)?);
            }
            ("ScalarVariable", kind) if Kind::from_element(kind).is_some() => {
                let v = md
                    .variables
                    .last_mut()
                    .ok_or_else(|| Error::new(line, "type element outside a variable"))?;
                v.kind = Kind::from_element(kind);
                v.declared_type = get("declaredType").unwrap_or_default();
                v.unit = get("unit").unwrap_or_default();
                v.start = get("start");
                v.min = get("min");
                v.max = get("max");
                v.derivative = match attrs.get("derivative") {
                    Some(d) => Some(
                        d.parse()
                            .map_err(|_| Error::new(line, "derivative must be an index"))?,
                    ),
                    None => None,
                };
            }
            ("Outputs" | "Derivatives" | "InitialUnknowns", "Unknown") => {
                let unknown = Unknown {
                    line,
                    index: number(line, attrs.get("index"), "Unknown index")?,
                    dependencies: match attrs.get("dependencies") {
                        Some(d) => Some(
                            d.split_whitespace()
                                .map(|x| {
                                    x.parse().map_err(|_| {
                                        Error::new(
                                            line,
                                            format!("dependency {x:?} is not an index"),
                                        )
                                    })
                                })
                                .collect::<Result<_, _>>()?,
                        ),
                        None => None,
                    },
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
        return Err(Error::new(
            0,
            "neither ModelExchange nor CoSimulation is declared",
        ));
    }
    Ok(md)
}

/// A `ScalarVariable` from its attributes; the type element fills in the rest.
fn variable(line: usize, attrs: &BTreeMap<String, String>) -> Result<Variable, Error> {
    let name = attrs.get("name").cloned().unwrap_or_default();
    let spelled =
        |key: &str, default: &str| attrs.get(key).map_or(default, String::as_str).to_string();
    let causality = spelled("causality", "local");
    let variability = spelled("variability", "continuous");
    let bad = |what: &str, value: &str| {
        Error::new(line, format!("variable {name:?}: unknown {what} {value:?}"))
    };
    Ok(Variable {
        line,
        value_reference: number(
            line,
            attrs.get("valueReference"),
            "ScalarVariable valueReference",
        )?,
        causality: Causality::from_attribute(&causality)
            .ok_or_else(|| bad("causality", &causality))?,
        variability: Variability::from_attribute(&variability)
            .ok_or_else(|| bad("variability", &variability))?,
        initial_attribute: match attrs.get("initial") {
            Some(i) => Some(Initial::from_attribute(i).ok_or_else(|| bad("initial", i))?),
            None => None,
        },
        description: attrs.get("description").cloned().unwrap_or_default(),
        kind: None,
        declared_type: String::new(),
        unit: String::new(),
        start: None,
        min: None,
        max: None,
        derivative: None,
        name,
    })
}
