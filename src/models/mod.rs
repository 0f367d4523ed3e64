//! Pure-Rust physics of the sbw4ws models, free of FMI.

pub mod checks;
pub mod driver;
pub mod dual;
pub mod four_ws;
pub mod lqg;
pub mod memory;
pub mod numeric;
pub mod steer_by_wire;
pub mod tyre;
pub mod vehicle;
