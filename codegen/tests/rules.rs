//! The code generator accepts a well-formed description and refuses each kind of broken
//! one with a message naming the line and the rule: fixtures made from
//! `fixtures/Minimal.xml` by one edit each.

use sbw4ws_codegen::{Error, process};

const MINIMAL: &str = include_str!("fixtures/Minimal.xml");

fn run(text: &str) -> Result<String, Error> {
    process("Minimal", "Minimal.xml", text)
}

/// `MINIMAL` with `from` replaced by `to` (which must occur).
fn broken(from: &str, to: &str) -> String {
    assert!(MINIMAL.contains(from), "fixture lacks {from:?}");
    MINIMAL.replacen(from, to, 1)
}

/// The error for `MINIMAL` with one edit, which must mention `expected` and, when the
/// rule concerns one element, its line.
fn refused(from: &str, to: &str, expected: &str) -> Error {
    let err = run(&broken(from, to)).expect_err(expected);
    assert!(err.message.contains(expected), "{expected:?} not in {err}");
    err
}

#[test]
fn the_minimal_description_generates_its_module() {
    let code = run(MINIMAL).unwrap();
    for expected in [
        "pub const GUID: &str = \"{00000000-0000-0000-0000-000000000001}\";",
        "pub const DER_V: u32 = 6;",
        "pub const M: f64 = 1.0;",
        "pub mod damping {",
        "pub const QUADRATIC: i32 = 2;",
        "pub static STATE_VRS: [u32; 2] = [3, 4];",
        "pub static DERIVATIVE_VRS: [u32; 2] = [5, 6];",
        "causality: Causality::Input, variability: Variability::Continuous, initial: Initial::None",
        "min: -10.0, max: 10.0",
        "max_substeps: Some(8)",
    ] {
        assert!(code.contains(expected), "{expected:?} missing");
    }
}

#[test]
fn malformed_xml_is_refused_with_its_line() {
    let err = refused("</ModelVariables>", "</ModelVariable>", "malformed XML");
    assert!(err.line > 30, "{err}");
}

#[test]
fn wrong_version_guid_and_file_name_are_refused() {
    refused(
        "fmiVersion=\"2.0\"",
        "fmiVersion=\"3.0\"",
        "fmiVersion must be \"2.0\"",
    );
    refused(
        "guid=\"{00000000-0000-0000-0000-000000000001}\"",
        "guid=\"0000\"",
        "the guid must be written",
    );
    refused(
        " guid=\"{00000000-0000-0000-0000-000000000001}\"",
        "",
        "has no guid",
    );
    let err = process("Other", "Other.xml", MINIMAL).unwrap_err();
    assert!(err.message.contains("must be named Minimal.xml"), "{err}");
    refused(
        "<ModelExchange modelIdentifier=\"Minimal\"/>",
        "<ModelExchange modelIdentifier=\"Other\"/>",
        "modelIdentifiers differ",
    );
}

#[test]
fn variable_rules_are_enforced() {
    let err = refused(
        "name=\"v\" valueReference=\"4\"",
        "name=\"x\" valueReference=\"4\"",
        "not unique",
    );
    assert_eq!(err.line, 28, "the line of the second \"x\"");
    refused(
        "valueReference=\"4\"",
        "valueReference=\"7\"",
        "valueReference must be 4",
    );
    refused(
        "<Real unit=\"N\" start=\"0\"",
        "<Real start=\"0\"",
        "every Real needs a unit",
    );
    refused(
        "<Real unit=\"N\" start=\"0\"",
        "<Real unit=\"lbf\" start=\"0\"",
        "not in UnitDefinitions",
    );
    refused(
        "<Real unit=\"kg\" start=\"1\" min=\"0.001\"/>",
        "<Real unit=\"kg\" start=\"0\" min=\"0.001\"/>",
        "lies outside",
    );
    refused(
        "<Real unit=\"N\" start=\"0\" min",
        "<Real unit=\"N\" min",
        "needs a start value",
    );
    refused(
        "<Real unit=\"m/s2\"/>",
        "<Real unit=\"m/s2\" start=\"1\"/>",
        "must not have a start value",
    );
    refused(
        "declaredType=\"Damping\" start=\"1\"",
        "declaredType=\"Damping\" start=\"3\"",
        "not an item of Damping",
    );
    refused(
        "declaredType=\"Damping\"",
        "declaredType=\"Friction\"",
        "unknown enumeration type",
    );
    refused(
        "causality=\"input\"",
        "causality=\"inlet\"",
        "unknown causality \"inlet\"",
    );
    refused(
        "variability=\"tunable\"",
        "variability=\"sometimes\"",
        "unknown variability",
    );
    refused(
        "derivative=\"4\"",
        "derivative=\"40\"",
        "derivative index 40 does not exist",
    );
    refused(
        "<Integer start=\"100000\" min=\"1\"/>",
        "<Integer start=\"100000\"/>",
        "max_substeps with min >= 1",
    );
    refused(
        "name=\"max_substeps\"",
        "name=\"substeps\"",
        "needs an Integer parameter max_substeps",
    );
}

#[test]
fn model_structure_rules_are_enforced() {
    refused(
        "      <Unknown index=\"8\" dependencies=\"3 5\"/>\n    </Outputs>",
        "    </Outputs>",
        "each output exactly once",
    );
    refused(
        "<Unknown index=\"8\" dependencies=\"3 5\"/>",
        "<Unknown index=\"8\" dependencies=\"1 5\"/>",
        "is not an input or a state",
    );
    refused(
        "<Unknown index=\"7\" dependencies=\"3 5\"/>",
        "<Unknown index=\"7\" dependencies=\"3 50\"/>",
        "dependency 50 does not exist",
    );
    refused(
        "      <Unknown index=\"8\" dependencies=\"1 3 5\"/>\n",
        "",
        "InitialUnknowns must be exactly",
    );
    refused(
        "<Unknown index=\"7\" dependencies=\"1 3 5\"/>",
        "<Unknown index=\"7\" dependencies=\"1 3 8\"/>",
        "initial=\"exact\"",
    );
    refused(
        "<Unknown index=\"6\" dependencies=\"5\"/>\n      <Unknown index=\"7\" dependencies=\"3 5\"/>",
        "<Unknown index=\"4\" dependencies=\"5\"/>\n      <Unknown index=\"7\" dependencies=\"3 5\"/>",
        "needs derivative=",
    );
}
