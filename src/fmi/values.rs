//! A store of every variable's current value, indexed by value reference and filled from the
//! XML's start values, so an FMU binding need not repeat its variable list: parameters and
//! inputs are read from here, outputs written here, and snapshots capture it whole.
//!
//! Strings (FMI 2.0 `fmi2String`) are kept only for the String variables, in value-reference
//! order; they change only before initialization (their variability is fixed), so the
//! Real, Integer and Boolean paths never touch them.

use super::model::StateVisitor;
use super::variables::{Kind, ModelDescription, Start};

/// Current values of all variables of one instance.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueStore {
    reals: Vec<f64>,
    integers: Vec<i32>,
    booleans: Vec<bool>,
    /// `(value reference, value)` of every String variable, by value reference.
    strings: Vec<(u32, String)>,
}

impl ValueStore {
    /// Every variable at its start value (zero where it has none).
    pub fn from_start(description: &ModelDescription) -> Self {
        let n = description.variables.len();
        let mut store = Self {
            reals: vec![0.0; n],
            integers: vec![0; n],
            booleans: vec![false; n],
            strings: Vec::new(),
        };
        for v in description.variables {
            let i = v.value_reference as usize;
            match v.start {
                Start::Real(x) => store.reals[i] = x,
                Start::Integer(k) => store.integers[i] = k,
                Start::Boolean(b) => store.booleans[i] = b,
                Start::String(_) | Start::None => {}
            }
            if v.kind == Kind::String {
                let start = match v.start {
                    Start::String(text) => text,
                    _ => "",
                };
                store.strings.push((v.value_reference, start.to_string()));
            }
        }
        store
    }

    pub fn real(&self, vr: u32) -> f64 {
        self.reals[vr as usize]
    }

    pub fn set_real(&mut self, vr: u32, value: f64) {
        self.reals[vr as usize] = value;
    }

    pub fn integer(&self, vr: u32) -> i32 {
        self.integers[vr as usize]
    }

    pub fn set_integer(&mut self, vr: u32, value: i32) {
        self.integers[vr as usize] = value;
    }

    pub fn boolean(&self, vr: u32) -> bool {
        self.booleans[vr as usize]
    }

    pub fn set_boolean(&mut self, vr: u32, value: bool) {
        self.booleans[vr as usize] = value;
    }

    fn string_slot(&self, vr: u32) -> Option<usize> {
        self.strings.binary_search_by_key(&vr, |(k, _)| *k).ok()
    }

    /// The value of the String variable `vr` (empty for a variable of another type).
    pub fn string(&self, vr: u32) -> &str {
        self.string_slot(vr)
            .map_or("", |i| self.strings[i].1.as_str())
    }

    /// Writes the String variable `vr` (ignored for a variable of another type).
    pub fn set_string(&mut self, vr: u32, value: &str) {
        if let Some(i) = self.string_slot(vr) {
            let slot = &mut self.strings[i].1;
            slot.clear();
            slot.push_str(value);
        }
    }

    /// Copies the values at `vrs` into `out`.
    pub fn gather(&self, vrs: &[u32], out: &mut [f64]) {
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.reals[vr as usize];
        }
    }

    /// Writes `values` to the variables at `vrs`.
    pub fn scatter(&mut self, vrs: &[u32], values: &[f64]) {
        for (&v, &vr) in values.iter().zip(vrs) {
            self.reals[vr as usize] = v;
        }
    }

    /// Visits every value, for FMU-state snapshots.
    pub fn visit(&mut self, visitor: &mut dyn StateVisitor) {
        self.reals.iter_mut().for_each(|x| visitor.real(x));
        self.integers.iter_mut().for_each(|x| visitor.integer(x));
        self.booleans.iter_mut().for_each(|x| visitor.boolean(x));
        self.strings.iter_mut().for_each(|(_, x)| visitor.string(x));
    }
}
