//! What the packager records about a build: the binaries of each platform (FMI 2.0 section
//! 2.3, `binaries/<platform>/`), how each was built and what it needs (told by the Makefile),
//! how each is tested, and the generation date of `modelDescription.xml` (section 2.2.1,
//! `generationDateAndTime`), taken from `SOURCE_DATE_EPOCH` or the last commit so that a
//! rebuild of the same commit gives the same bytes.

use std::process::Command;

/// A platform folder of the FMU archive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
}

impl Platform {
    /// The platform of a `--linux64`-style option (`--lib` is the old name of `--linux64`).
    pub fn from_option(option: &str) -> Option<Platform> {
        match option {
            "--lib" | "--linux64" => Some(Platform::Linux64),
            "--win64" => Some(Platform::Win64),
            "--darwin64" => Some(Platform::Darwin64),
            _ => None,
        }
    }

    pub fn from_name(name: &str) -> Option<Platform> {
        [Platform::Linux64, Platform::Win64, Platform::Darwin64]
            .into_iter()
            .find(|p| p.name() == name)
    }

    /// The folder name under `binaries/`.
    pub fn name(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
        }
    }

    /// The archive entry of the library of `identifier`.
    pub fn entry(self, identifier: &str) -> String {
        let extension = match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
            Platform::Darwin64 => "dylib",
        };
        format!("binaries/{}/{identifier}.{extension}", self.name())
    }

    /// What the binary needs when the build did not say.
    pub fn default_needs(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64 Linux; the glibc of the build machine or newer",
            Platform::Win64 => "x86_64 Windows; system DLLs only",
            Platform::Darwin64 => "macOS on x86_64 or arm64 (one universal library)",
        }
    }

    /// How the test suite of sbw4ws checks this binary.
    pub fn tested(self) -> &'static str {
        match self {
            Platform::Linux64 => {
                "run by the sbw4ws test suite on Debian x86_64: the fmpy suite and the C-ABI \
                 conformance tests load this library; its dynamic symbol table is checked (glibc \
                 symbol versions, linked libraries, exports), and a lane change matches a native \
                 build's to rounding"
            }
            Platform::Win64 => {
                "run by the sbw4ws test suite under wine and compared with linux64 to rounding; its \
                 imports are checked to be Windows system DLLs only"
            }
            Platform::Darwin64 => {
                "cross-compiled on Linux and checked by the sbw4ws test suite for both architectures \
                 (x86_64, arm64) and the 44 exported fmi2 functions; not run (no Mac in the test \
                 setup)"
            }
        }
    }
}

/// One shared library for one platform.
pub struct Binary {
    pub platform: Platform,
    pub data: Vec<u8>,
    pub built_with: String,
    pub needs: String,
}

/// `documentation/build-info.txt`: how each binary was built, what it needs, how it is tested.
pub fn text(identifier: &str, binaries: &[Binary], date: Option<&str>) -> String {
    let mut out = format!(
        "{identifier} FMU, packaged by sbw4ws {}; generationDateAndTime {}\n",
        env!("CARGO_PKG_VERSION"),
        date.unwrap_or("not set")
    );
    for b in binaries {
        out.push_str(&format!(
            "\n{}\n  built with:  {}\n  needs:       {}\n  tested:      {}\n",
            b.platform.entry(identifier),
            b.built_with,
            b.needs,
            b.platform.tested()
        ));
    }
    out
}

/// The generation date: `SOURCE_DATE_EPOCH` (reproducible-builds convention) if set, else the
/// committer time of `HEAD` when the sources are a git checkout, else none.
pub fn source_date() -> Result<Option<String>, String> {
    if let Ok(epoch) = std::env::var("SOURCE_DATE_EPOCH") {
        let seconds: i64 = epoch
            .trim()
            .parse()
            .map_err(|_| format!("SOURCE_DATE_EPOCH={epoch:?} is not a number of seconds"))?;
        return Ok(Some(utc_date_time(seconds)));
    }
    let commit = Command::new("git")
        .args(["log", "-1", "--format=%ct"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output();
    Ok(commit
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8_lossy(&o.stdout).trim().parse().ok())
        .map(utc_date_time))
}

/// `seconds` since 1970-01-01T00:00:00Z as `YYYY-MM-DDThh:mm:ssZ` (the proleptic Gregorian
/// calendar, days to civil date after H. Hinnant's algorithm).
pub fn utc_date_time(seconds: i64) -> String {
    let (days, time) = (seconds.div_euclid(86_400), seconds.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z - era * 146_097;
    let year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let mp = (5 * day_of_year + 2) / 153;
    let day = day_of_year - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        time / 3600,
        time % 3600 / 60,
        time % 60
    )
}

/// Checks that `date` reads `YYYY-MM-DDThh:mm:ssZ`.
pub fn check_date(date: &str) -> Result<(), String> {
    let pattern = "dddd-dd-ddTdd:dd:ddZ";
    let matches = date.len() == pattern.len()
        && date.bytes().zip(pattern.bytes()).all(|(c, p)| match p {
            b'd' => c.is_ascii_digit(),
            _ => c == p,
        });
    if matches {
        Ok(())
    } else {
        Err(format!("--date {date:?} is not YYYY-MM-DDThh:mm:ssZ"))
    }
}

/// The model description with `generationDateAndTime` as the first attribute of
/// `fmiModelDescription` (unchanged when `date` is `None`).
pub fn with_generation_date(xml: &str, date: Option<&str>) -> Result<String, String> {
    let Some(date) = date else {
        return Ok(xml.to_string());
    };
    const ROOT: &str = "<fmiModelDescription";
    let at = xml
        .find(ROOT)
        .ok_or("the model description has no <fmiModelDescription")?
        + ROOT.len();
    let tag_end = xml[at..].find('>').map_or(xml.len(), |e| at + e);
    if xml[at..tag_end].contains("generationDateAndTime") {
        return Err(
            "the source XML sets generationDateAndTime itself; the packager sets it".into(),
        );
    }
    Ok(format!(
        "{}\n  generationDateAndTime=\"{date}\"{}",
        &xml[..at],
        &xml[at..]
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_are_utc_civil_dates() {
        assert_eq!(utc_date_time(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc_date_time(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc_date_time(1_700_000_000), "2023-11-14T22:13:20Z");
        assert_eq!(utc_date_time(-1), "1969-12-31T23:59:59Z");
        assert!(check_date(&utc_date_time(4_102_444_799)).is_ok());
        assert!(check_date("2026-1-01T00:00:00Z").is_err());
    }

    #[test]
    fn the_date_goes_into_the_root_element_once() {
        let xml = "<?xml version=\"1.0\"?>\n<fmiModelDescription\n  fmiVersion=\"2.0\">\n</fmiModelDescription>\n";
        let dated = with_generation_date(xml, Some("2026-01-02T03:04:05Z")).unwrap();
        assert!(dated.contains(
            "<fmiModelDescription\n  generationDateAndTime=\"2026-01-02T03:04:05Z\"\n  fmiVersion"
        ));
        assert!(with_generation_date(&dated, Some("2026-01-02T03:04:05Z")).is_err());
        assert_eq!(with_generation_date(xml, None).unwrap(), xml);
    }
}
