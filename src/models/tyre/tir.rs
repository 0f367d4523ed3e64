//! A reader of tyre property files (`.tir`, the TYDEX/ADAMS "TIR" format of the Magic
//! Formula): INI-like text with `[SECTION]` headers, `KEY = value` lines, `$` and `!`
//! comments (anywhere outside a quoted string), quoted strings, and table sections whose
//! rows are bare numbers under a `{column names}` line (e.g. `[SHAPE]`).
//!
//! Sections and keys are read by name (case-insensitive); every key is kept, and the ones a
//! model does not ask for are ignored. Values of dimensional keys are converted to SI from
//! the units that `[UNITS]` declares ([`dimension_of`] lists those keys); Magic Formula
//! coefficients are dimensionless (angles in radians) and are read as they stand. Which
//! Magic Formula a file holds is [`MfVersion::of`]: `FITTYP` 6 or 21 (MF 5.2), 61 (MF 6.1),
//! or, without `FITTYP`, `PROPERTY_FILE_FORMAT = 'PAC2002'` (the MF 5.2 format's ADAMS
//! name); anything else is refused.
//!
//! Every error ([`TirError`]) names the file, and the line and key where there is one.

use std::fmt;
use std::path::Path;

/// An error reading a `.tir` file: where (file, line, key) and what.
#[derive(Debug, Clone, PartialEq)]
pub struct TirError {
    /// The file as the user named it.
    pub file: String,
    /// 1-based line number, when the error is on one line.
    pub line: Option<usize>,
    /// The key concerned (`SECTION.KEY`), when there is one.
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for TirError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "tyre file {}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ", line {line}")?;
        }
        if let Some(key) = &self.key {
            write!(f, ", key {key}")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for TirError {}

/// A value as written in the file.
#[derive(Debug, Clone, PartialEq)]
pub enum TirValue {
    /// A number (in the file's units; [`TirFile::real`] converts to SI).
    Number(f64),
    /// A quoted string, or an unquoted word that is not a number.
    Text(String),
}

/// One `KEY = value` line.
#[derive(Debug, Clone, PartialEq)]
struct Entry {
    section: String,
    key: String,
    value: TirValue,
    line: usize,
}

/// Which Magic Formula a file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MfVersion {
    /// MF 5.2 (`FITTYP` 6 or 21, or `PROPERTY_FILE_FORMAT = 'PAC2002'`).
    Mf52,
    /// MF 6.1 (`FITTYP` 61).
    Mf61,
}

impl MfVersion {
    /// The version of `file`, or an error naming `FITTYP` when it is not one of these.
    pub fn of(file: &TirFile) -> Result<Self, TirError> {
        match file.find("MODEL", "FITTYP") {
            Some(entry) => match &entry.value {
                TirValue::Number(n) if *n == 6.0 || *n == 21.0 => Ok(Self::Mf52),
                TirValue::Number(n) if *n == 61.0 => Ok(Self::Mf61),
                value => Err(file.error_at(
                    entry,
                    format!(
                        "FITTYP {} is not supported (6 or 21: MF 5.2, 61: MF 6.1)",
                        show(value)
                    ),
                )),
            },
            None => match file.find("MODEL", "PROPERTY_FILE_FORMAT") {
                Some(entry) if matches!(&entry.value, TirValue::Text(t) if t.eq_ignore_ascii_case("PAC2002")) => {
                    Ok(Self::Mf52)
                }
                _ => Err(file.error(
                    Some("MODEL.FITTYP"),
                    "missing: no FITTYP (6 or 21: MF 5.2, 61: MF 6.1) and no \
                     PROPERTY_FILE_FORMAT = 'PAC2002'"
                        .into(),
                )),
            },
        }
    }
}

fn show(value: &TirValue) -> String {
    match value {
        TirValue::Number(n) => n.to_string(),
        TirValue::Text(t) => format!("'{t}'"),
    }
}

/// Physical dimension of a key's value: exponents of length, force, time, and whether it
/// is an angle. Keys not listed by [`dimension_of`] are dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Dimension {
    pub length: i32,
    pub force: i32,
    pub time: i32,
    pub mass: i32,
    pub angle: bool,
}

const fn dim(length: i32, force: i32, time: i32) -> Dimension {
    Dimension {
        length,
        force,
        time,
        mass: 0,
        angle: false,
    }
}

/// The dimension of the dimensional keys of the format (the ones whose value `[UNITS]`
/// governs); every other key, the Magic Formula coefficients among them, is dimensionless.
pub fn dimension_of(key: &str) -> Dimension {
    match key {
        "UNLOADED_RADIUS" | "WIDTH" | "RIM_RADIUS" | "RIM_WIDTH" | "BOTTOM_OFFST" => dim(1, 0, 0),
        "FNOMIN" | "FZMIN" | "FZMAX" => dim(0, 1, 0),
        "VERTICAL_STIFFNESS" | "LONGITUDINAL_STIFFNESS" | "LATERAL_STIFFNESS" | "BOTTOM_STIFF" => {
            dim(-1, 1, 0)
        }
        "VERTICAL_DAMPING" => dim(-1, 1, 1),
        "LONGVL" | "VXLOW" => dim(1, 0, -1),
        "NOMPRES" | "INFLPRES" | "PRESMIN" | "PRESMAX" => dim(-2, 1, 0),
        "ALPMIN" | "ALPMAX" | "CAMMIN" | "CAMMAX" => Dimension {
            angle: true,
            ..Dimension::default()
        },
        "MASS" | "BELT_MASS" | "MBELT" => Dimension {
            mass: 1,
            ..Dimension::default()
        },
        _ => Dimension::default(),
    }
}

/// SI factors of the file's units.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Units {
    length: f64,
    force: f64,
    time: f64,
    mass: f64,
    angle: f64,
    /// Pressure, when `[UNITS]` names one; otherwise force / length^2.
    pressure: Option<f64>,
}

impl Units {
    fn factor(&self, d: Dimension) -> f64 {
        if d == dim(-2, 1, 0)
            && let Some(p) = self.pressure
        {
            return p;
        }
        let mut f = self.length.powi(d.length) * self.force.powi(d.force) * self.time.powi(d.time);
        f *= self.mass.powi(d.mass);
        if d.angle {
            f *= self.angle;
        }
        f
    }
}

/// SI factor of a unit name in `[UNITS]`, for the quantity `what`.
fn unit_factor(what: &str, name: &str) -> Option<f64> {
    let n = name.to_ascii_lowercase();
    let f = match (what, n.as_str()) {
        ("LENGTH", "meter" | "metre" | "m") => 1.0,
        ("LENGTH", "millimeter" | "millimetre" | "mm") => 1e-3,
        ("LENGTH", "centimeter" | "centimetre" | "cm") => 1e-2,
        ("LENGTH", "kilometer" | "kilometre" | "km") => 1e3,
        ("LENGTH", "inch" | "in") => 0.0254,
        ("LENGTH", "foot" | "ft") => 0.3048,
        ("FORCE", "newton" | "n") => 1.0,
        ("FORCE", "kilonewton" | "kn") => 1e3,
        ("FORCE", "pound_force" | "lbf") => 4.448_221_615_260_5,
        ("FORCE", "kg_force" | "kgf") => 9.806_65,
        ("ANGLE", "radian" | "radians" | "rad") => 1.0,
        ("ANGLE", "degree" | "degrees" | "deg") => std::f64::consts::PI / 180.0,
        ("MASS", "kg" | "kilogram") => 1.0,
        ("MASS", "gram" | "g") => 1e-3,
        ("MASS", "tonne" | "t") => 1e3,
        ("MASS", "pound_mass" | "lbm") => 0.453_592_37,
        ("TIME", "second" | "sec" | "s") => 1.0,
        ("TIME", "millisecond" | "ms") => 1e-3,
        ("TIME", "minute" | "min") => 60.0,
        ("TIME", "hour" | "h") => 3600.0,
        ("PRESSURE", "pascal" | "pa") => 1.0,
        ("PRESSURE", "kpa" | "kilopascal") => 1e3,
        ("PRESSURE", "bar") => 1e5,
        ("PRESSURE", "psi") => 6_894.757_293_168,
        _ => return None,
    };
    Some(f)
}

/// A parsed `.tir` file.
#[derive(Debug, Clone, PartialEq)]
pub struct TirFile {
    name: String,
    entries: Vec<Entry>,
    units: Units,
}

/// The largest tyre property file read, in bytes (1 MiB): a `.tir` is a few tens of
/// kilobytes; anything larger, or anything that is not a regular file (a directory, a
/// device such as `/dev/zero`, a pipe), is refused before it is read.
pub const MAX_TIR_BYTES: u64 = 1 << 20;

impl TirFile {
    /// Reads and parses the file at `path`: a regular file of at most [`MAX_TIR_BYTES`].
    pub fn read(path: &Path) -> Result<Self, TirError> {
        use std::io::Read;
        let name = path.display().to_string();
        let fail = |message: String| TirError {
            file: name.clone(),
            line: None,
            key: None,
            message,
        };
        let unreadable = |e: std::io::Error| fail(format!("cannot be read: {e}"));
        // The kind first, without opening: opening a pipe would wait for a writer.
        let kind = std::fs::metadata(path).map_err(unreadable)?.file_type();
        if !kind.is_file() {
            let what = if kind.is_dir() {
                "a directory"
            } else {
                "a device, pipe or socket"
            };
            return Err(fail(format!(
                "is {what}, not a regular file: a tyre property file is a regular file"
            )));
        }
        let file = std::fs::File::open(path).map_err(unreadable)?;
        let too_large = |size: u64| {
            fail(format!(
                "is {size} bytes, larger than the {MAX_TIR_BYTES} bytes (1 MiB) a tyre \
                 property file may have"
            ))
        };
        let size = file.metadata().map_err(unreadable)?.len();
        if size > MAX_TIR_BYTES {
            return Err(too_large(size));
        }
        // Read no more than the bound even if the file grows meanwhile.
        let mut bytes = Vec::with_capacity(size as usize);
        file.take(MAX_TIR_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(unreadable)?;
        if bytes.len() as u64 > MAX_TIR_BYTES {
            return Err(too_large(bytes.len() as u64));
        }
        let text = String::from_utf8_lossy(&bytes);
        Self::parse(&name, &text)
    }

    /// Parses `text`; `name` is the file's name for messages.
    pub fn parse(name: &str, text: &str) -> Result<Self, TirError> {
        let mut file = TirFile {
            name: name.to_string(),
            entries: Vec::new(),
            units: Units {
                length: 1.0,
                force: 1.0,
                time: 1.0,
                mass: 1.0,
                angle: 1.0,
                pressure: None,
            },
        };
        let mut section: Option<String> = None;
        let mut table = false;
        for (index, raw) in text.lines().enumerate() {
            let line = index + 1;
            let content = strip_comment(raw).trim();
            if content.is_empty() {
                continue;
            }
            let at = |message: String| TirError {
                file: name.to_string(),
                line: Some(line),
                key: None,
                message,
            };
            if let Some(rest) = content.strip_prefix('[') {
                let Some(head) = rest.strip_suffix(']') else {
                    return Err(at(format!("cannot read section header '{content}'")));
                };
                section = Some(head.trim().to_ascii_uppercase());
                table = false;
                continue;
            }
            if content.starts_with('{') && content.ends_with('}') {
                table = true;
                continue;
            }
            if table && content.split_whitespace().all(|w| w.parse::<f64>().is_ok()) {
                continue;
            }
            let Some((key, value)) = content.split_once('=') else {
                return Err(at(format!(
                    "cannot read line '{content}' (expected KEY = value)"
                )));
            };
            let key = key.trim().to_ascii_uppercase();
            if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(at(format!("cannot read key '{}'", key.trim())));
            }
            let Some(section) = &section else {
                return Err(at(format!("key {key} comes before any [SECTION]")));
            };
            let value = parse_value(value.trim()).map_err(|m| TirError {
                key: Some(format!("{section}.{key}")),
                ..at(m)
            })?;
            file.entries.push(Entry {
                section: section.clone(),
                key,
                value,
                line,
            });
        }
        file.units = file.read_units()?;
        Ok(file)
    }

    /// The file's name, as given.
    pub fn name(&self) -> &str {
        &self.name
    }

    fn read_units(&self) -> Result<Units, TirError> {
        let mut units = self.units;
        for entry in self.entries.iter().filter(|e| e.section == "UNITS") {
            let TirValue::Text(unit) = &entry.value else {
                return Err(self.error_at(entry, "a unit must be a name, e.g. 'meter'".into()));
            };
            let factor = unit_factor(&entry.key, unit);
            let slot = match entry.key.as_str() {
                "LENGTH" => &mut units.length,
                "FORCE" => &mut units.force,
                "ANGLE" => &mut units.angle,
                "MASS" => &mut units.mass,
                "TIME" => &mut units.time,
                "PRESSURE" => {
                    units.pressure = Some(factor.ok_or_else(|| self.unknown_unit(entry, unit))?);
                    continue;
                }
                _ => continue,
            };
            *slot = factor.ok_or_else(|| self.unknown_unit(entry, unit))?;
        }
        Ok(units)
    }

    fn unknown_unit(&self, entry: &Entry, unit: &str) -> TirError {
        self.error_at(entry, format!("unit '{unit}' is not known"))
    }

    fn find(&self, section: &str, key: &str) -> Option<&Entry> {
        self.entries
            .iter()
            .rev()
            .find(|e| e.section == section && e.key == key)
    }

    /// The text value of `SECTION.KEY`, if the file has it as text.
    pub fn text(&self, section: &str, key: &str) -> Option<&str> {
        match &self.find(section, key)?.value {
            TirValue::Text(t) => Some(t),
            TirValue::Number(_) => None,
        }
    }

    /// The value of `SECTION.KEY` in SI units, `None` when the file does not have it, an
    /// error naming the line and key when it is not a number.
    pub fn real(&self, section: &str, key: &str) -> Result<Option<f64>, TirError> {
        let Some(entry) = self.find(section, key) else {
            return Ok(None);
        };
        match &entry.value {
            TirValue::Number(n) => Ok(Some(n * self.units.factor(dimension_of(key)))),
            TirValue::Text(t) => Err(self.error_at(entry, format!("value '{t}' is not a number"))),
        }
    }

    /// Like [`TirFile::real`], with an error naming the key when the file lacks it.
    pub fn required(&self, section: &str, key: &str) -> Result<f64, TirError> {
        self.real(section, key)?.ok_or_else(|| {
            self.error(
                Some(&format!("{section}.{key}")),
                "missing (required)".into(),
            )
        })
    }

    /// Like [`TirFile::real`], with `default` when the file lacks the key.
    pub fn optional(&self, section: &str, key: &str, default: f64) -> Result<f64, TirError> {
        Ok(self.real(section, key)?.unwrap_or(default))
    }

    /// Names (`SECTION.KEY`) of every key in the file, in file order.
    pub fn keys(&self) -> impl Iterator<Item = String> + '_ {
        self.entries
            .iter()
            .map(|e| format!("{}.{}", e.section, e.key))
    }

    /// An error about `key` (or the file as a whole).
    pub fn error(&self, key: Option<&str>, message: String) -> TirError {
        TirError {
            file: self.name.clone(),
            line: None,
            key: key.map(str::to_string),
            message,
        }
    }

    fn error_at(&self, entry: &Entry, message: String) -> TirError {
        TirError {
            file: self.name.clone(),
            line: Some(entry.line),
            key: Some(format!("{}.{}", entry.section, entry.key)),
            message,
        }
    }

    /// An error about the value of `SECTION.KEY`, at its line.
    pub fn invalid(&self, section: &str, key: &str, message: String) -> TirError {
        match self.find(section, key) {
            Some(entry) => self.error_at(entry, message),
            None => self.error(Some(&format!("{section}.{key}")), message),
        }
    }
}

/// The line without its comment: from the first `$` or `!` outside single or double quotes.
fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '\'' | '"') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, '$' | '!') => return &line[..i],
            _ => {}
        }
    }
    line
}

/// A value: a quoted string, a number, or a bare word.
fn parse_value(value: &str) -> Result<TirValue, String> {
    if value.is_empty() {
        return Err("has no value".into());
    }
    for q in ['\'', '"'] {
        if let Some(rest) = value.strip_prefix(q) {
            let Some(inner) = rest.strip_suffix(q) else {
                return Err(format!("unterminated string {value}"));
            };
            return Ok(TirValue::Text(inner.trim().to_string()));
        }
    }
    match value.parse::<f64>() {
        Ok(n) if n.is_finite() => Ok(TirValue::Number(n)),
        Ok(n) => Err(format!("value {n} is not finite")),
        Err(_) => Ok(TirValue::Text(value.to_string())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "\
$---- header ! still a comment
[MDI_HEADER]
FILE_TYPE = 'tir'  $ type
[UNITS]
LENGTH = 'mm'
FORCE = 'kN'
ANGLE = 'deg'
[MODEL]
FITTYP = 61
TYRESIDE = 'LEFT'
LONGVL = 16.7 ! speed
[DIMENSION]
UNLOADED_RADIUS = 310
[SHAPE]
{radial width}
 1.0 0.0
 0.9 1.0
[VERTICAL]
FNOMIN = 4.0
VERTICAL_STIFFNESS = 0.2
[SLIP_ANGLE_RANGE]
ALPMAX = 90
[LATERAL_COEFFICIENTS]
PCY1 = 1.3e+000
FUTURE_KEY = 7
";

    fn parse(text: &str) -> Result<TirFile, TirError> {
        TirFile::parse("t.tir", text)
    }

    #[test]
    fn reads_sections_keys_units_and_comments() {
        let f = parse(SMALL).unwrap();
        assert_eq!(MfVersion::of(&f), Ok(MfVersion::Mf61));
        assert_eq!(f.text("MODEL", "TYRESIDE"), Some("LEFT"));
        assert_eq!(f.text("MDI_HEADER", "FILE_TYPE"), Some("tir"));
        let r = |s, k| f.required(s, k).unwrap();
        assert!((r("DIMENSION", "UNLOADED_RADIUS") - 0.31).abs() < 1e-15);
        assert_eq!(r("VERTICAL", "FNOMIN"), 4000.0);
        assert!((r("VERTICAL", "VERTICAL_STIFFNESS") - 200e3).abs() < 1e-9);
        assert!((r("MODEL", "LONGVL") - 16.7e-3).abs() < 1e-15);
        assert!((r("SLIP_ANGLE_RANGE", "ALPMAX") - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        // Coefficients are dimensionless: no conversion.
        assert_eq!(r("LATERAL_COEFFICIENTS", "PCY1"), 1.3);
        // Unknown keys are kept (and ignored by the models).
        assert!(f.keys().any(|k| k == "LATERAL_COEFFICIENTS.FUTURE_KEY"));
        assert_eq!(f.optional("LATERAL_COEFFICIENTS", "PCY2", 5.0), Ok(5.0));
        assert_eq!(f.real("LATERAL_COEFFICIENTS", "PCY2"), Ok(None));
    }

    #[test]
    fn missing_file_is_named() {
        let e = TirFile::read(Path::new("/nonexistent/none.tir")).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("/nonexistent/none.tir") && m.contains("cannot be read"),
            "{m}"
        );
    }

    #[test]
    fn unreadable_line_is_named_with_its_line() {
        let text = SMALL.replace("PCY1 = 1.3e+000", "PCY1 1.3");
        let e = parse(&text).unwrap_err();
        assert_eq!(e.line, Some(24));
        let m = e.to_string();
        assert!(
            m.contains("t.tir, line 24") && m.contains("PCY1 1.3"),
            "{m}"
        );
        let e = parse("[A\nX = 1").unwrap_err();
        assert_eq!(e.line, Some(1), "{e}");
        let e = parse("X = 1").unwrap_err();
        assert!(e.to_string().contains("before any [SECTION]"), "{e}");
    }

    #[test]
    fn missing_required_key_is_named() {
        let f = parse(SMALL).unwrap();
        let e = f.required("VERTICAL", "PFZ1").unwrap_err();
        assert_eq!(
            e.to_string(),
            "tyre file t.tir, key VERTICAL.PFZ1: missing (required)"
        );
    }

    #[test]
    fn unsupported_fittyp_is_refused() {
        for (bad, shown) in [("62", "62"), ("5", "5"), ("'MF61'", "'MF61'")] {
            let f = parse(&SMALL.replace("FITTYP = 61", &format!("FITTYP = {bad}"))).unwrap();
            let e = MfVersion::of(&f).unwrap_err();
            assert_eq!(e.line, Some(9));
            assert!(
                e.to_string()
                    .contains(&format!("MODEL.FITTYP: FITTYP {shown} is not supported")),
                "{e}"
            );
        }
        for fit in ["6", "21"] {
            let f = parse(&SMALL.replace("FITTYP = 61", &format!("FITTYP = {fit}"))).unwrap();
            assert_eq!(MfVersion::of(&f), Ok(MfVersion::Mf52));
        }
        let f = parse(&SMALL.replace("FITTYP = 61", "")).unwrap();
        assert!(
            MfVersion::of(&f)
                .unwrap_err()
                .to_string()
                .contains("no FITTYP")
        );
        let f = parse(&SMALL.replace("FITTYP = 61", "PROPERTY_FILE_FORMAT = 'PAC2002'")).unwrap();
        assert_eq!(MfVersion::of(&f), Ok(MfVersion::Mf52));
    }

    #[test]
    fn non_numeric_value_is_named() {
        let f = parse(&SMALL.replace("PCY1 = 1.3e+000", "PCY1 = 1.3.0")).unwrap();
        let e = f.required("LATERAL_COEFFICIENTS", "PCY1").unwrap_err();
        assert_eq!(e.line, Some(24));
        assert_eq!(
            e.to_string(),
            "tyre file t.tir, line 24, key LATERAL_COEFFICIENTS.PCY1: value '1.3.0' is not a number"
        );
        let e = parse(&SMALL.replace("1.3e+000", "")).unwrap_err();
        assert!(e.to_string().contains("PCY1: has no value"), "{e}");
        let e = parse(&SMALL.replace("'mm'", "'furlong'")).unwrap_err();
        assert!(
            e.to_string().contains("UNITS.LENGTH: unit 'furlong'"),
            "{e}"
        );
    }

    #[test]
    fn comment_marks_inside_quotes_are_text() {
        let f = parse("[MODEL]\nNAME = 'a$b!c' $ comment\n").unwrap();
        assert_eq!(f.text("MODEL", "NAME"), Some("a$b!c"));
    }
}
