//! Build-time code of sbw4ws: reads a `modelDescription.xml`, checks it against the rules
//! of the FMI standard the Rust code relies on, and writes the Rust module the FMU binding
//! includes (GUID, value-reference constants, start values, enumeration constants and the
//! variable table).
//!
//! - [`vocabulary`]: the attribute enums of a variable (type, causality, variability,
//!   initial), shared with the FMI layer of `sbw4ws`, which re-exports them, so the table
//!   the generator writes and the code that reads it use one definition;
//! - `description` (feature `reader`): the XML read into a typed [`description::Description`]
//!   (FMI 2.0 section 2.2; an FMI 3.0 reader would fill the same struct);
//! - `rules`: the checks (unique names, value references, units, start values, the
//!   causality/variability/initial table, the ModelStructure sets of section 2.2.8);
//! - `rust`: the generated module.
//!
//! [`process`] runs all three; a failure names the line and the rule.

pub mod vocabulary;

#[cfg(feature = "reader")]
pub mod description;
#[cfg(feature = "reader")]
pub mod rules;
#[cfg(feature = "reader")]
pub mod rust;

/// Why a model description was refused: the line (0 when it concerns the whole file) and
/// the rule it breaks.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    pub line: usize,
    pub message: String,
}

impl Error {
    pub fn new(line: usize, message: impl Into<String>) -> Self {
        Self {
            line,
            message: message.into(),
        }
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line > 0 {
            write!(f, "line {}: {}", self.line, self.message)
        } else {
            f.write_str(&self.message)
        }
    }
}

/// Reads, checks and generates: the Rust module for the XML `text` of the file whose name
/// (without `.xml`) is `stem` and whose path the generated code includes as `xml_path`.
#[cfg(feature = "reader")]
pub fn process(stem: &str, xml_path: &str, text: &str) -> Result<String, Error> {
    let md = description::parse(text)?;
    rules::check(stem, &md)?;
    Ok(rust::generate(xml_path, &md))
}
