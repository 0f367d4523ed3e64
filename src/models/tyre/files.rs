//! Which tyre each wheel runs: the paper's tyre of its axle, or the Magic Formula tyre of a
//! property file named for the axle. The rule a vehicle binding applies to its
//! `tyre_file_front` / `tyre_file_rear` parameters:
//!
//! - an empty name keeps the axle's default tyre;
//! - an absolute path is read as it stands;
//! - a relative path is read from the FMU's resources folder (the directory the importer
//!   gives as `fmuResourceLocation`); without one it is refused, naming the file.
//!
//! A file's tyre is mounted on both sides of its axle, mirrored on the side opposite its
//! `TYRESIDE` ([`Mf61::mounted`]), so the result is one tyre per wheel, order fl, fr, rl, rr.

use super::AnyTyre;
use super::mf61::{Mf61, Side};
use super::tir::TirError;
use std::path::{Path, PathBuf};

/// The path a tyre file name refers to, or an error naming it.
pub fn resolve(name: &str, resources: Option<&Path>) -> Result<PathBuf, TirError> {
    let path = Path::new(name);
    if path.is_absolute() {
        return Ok(path.to_path_buf());
    }
    match resources {
        Some(dir) => Ok(dir.join(path)),
        None => Err(TirError {
            file: name.to_string(),
            line: None,
            key: None,
            message: "is relative, and the importer gave no resources folder".into(),
        }),
    }
}

/// One tyre per wheel (fl, fr, rl, rr): `defaults` (front, rear) where the axle's file name
/// is empty, the file's Magic Formula tyre, mounted left and right, where it is not.
pub fn wheel_tyres(
    files: [&str; 2],
    resources: Option<&Path>,
    defaults: [AnyTyre; 2],
) -> Result<[AnyTyre; 4], TirError> {
    let mut wheels = [defaults[0], defaults[0], defaults[1], defaults[1]];
    for (axle, name) in files.iter().enumerate() {
        if name.is_empty() {
            continue;
        }
        let tyre = Mf61::read(&resolve(name, resources)?)?;
        wheels[2 * axle] = AnyTyre::Mf61(tyre.mounted(Side::Left));
        wheels[2 * axle + 1] = AnyTyre::Mf61(tyre.mounted(Side::Right));
    }
    Ok(wheels)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::tyre::{Tyre, TyreInput};
    use crate::models::vehicle::VehicleParams;

    fn resources() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("resources")
    }

    #[test]
    fn relative_names_are_read_from_the_resources_folder() {
        let dir = resources();
        assert_eq!(
            resolve("tyres/paper_front.tir", Some(&dir)),
            Ok(dir.join("tyres/paper_front.tir"))
        );
        let absolute = dir.join("tyres/paper_rear.tir");
        let name = absolute.to_str().unwrap();
        assert_eq!(resolve(name, None), Ok(absolute.clone()));
        assert_eq!(resolve(name, Some(Path::new("/elsewhere"))), Ok(absolute));
        let e = resolve("tyres/paper_front.tir", None).unwrap_err();
        assert!(e.to_string().contains("tyres/paper_front.tir"), "{e}");
    }

    #[test]
    fn empty_names_keep_the_defaults_and_files_mount_on_both_sides() {
        let defaults = VehicleParams::default().axle_tyres();
        let dir = resources();
        let kept = wheel_tyres(["", ""], Some(&dir), defaults).unwrap();
        assert_eq!(kept, [defaults[0], defaults[0], defaults[1], defaults[1]]);
        let wheels = wheel_tyres(["", "tyres/paper_rear.tir"], Some(&dir), defaults).unwrap();
        assert_eq!(wheels[0], defaults[0]);
        let (AnyTyre::Mf61(left), AnyTyre::Mf61(right)) = (wheels[2], wheels[3]) else {
            panic!("rear wheels run the file's tyre: {wheels:?}")
        };
        assert!(!left.mirrored && right.mirrored, "the file is a LEFT tyre");
        // The paper file is symmetric: both sides give the same forces.
        let input = TyreInput {
            alpha: 0.04,
            kappa: -0.02,
            fz: 3500.0,
            mu: 0.85,
            vx_wheel: 20.0,
        };
        let (l, r) = (left.forces(&input), right.forces(&input));
        assert!((l.fy - r.fy).abs() < 1e-9 && (l.mz - r.mz).abs() < 1e-9);
    }

    #[test]
    fn a_bad_file_is_refused_with_its_name() {
        let defaults = VehicleParams::default().axle_tyres();
        let e = wheel_tyres(["tyres/none.tir", ""], Some(&resources()), defaults).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("tyres/none.tir") && m.contains("cannot be read"),
            "{m}"
        );
    }
}
