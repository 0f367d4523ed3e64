//! Read-or-write access to the memory of a discrete model (a controller's estimate, its noise
//! generator, a guard's timers), field by field in a fixed order, so that a host can save and
//! restore it (FMU snapshots) without the model knowing how. The same walk serves both
//! directions: a writer reads each field, a reader overwrites it.

/// Visits the fields of a model's memory in place.
pub trait MemoryVisitor {
    fn real(&mut self, value: &mut f64);
    fn word(&mut self, value: &mut u64);
    fn flag(&mut self, value: &mut bool);
}
