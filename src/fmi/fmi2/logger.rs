//! Logging through the importer's `fmi2CallbackLogger` (FMI 2.0 section 2.1.5) with the log
//! categories of the model description, switched by `fmi2SetDebugLogging`.
//!
//! The C logger is variadic and interprets its fourth argument as a `printf` format. It is
//! always called with the format `"%s"` and the message as the one argument, so a `%` in an
//! instance name or a message is printed verbatim and never read as a conversion.

use super::types::{CallbackFunctions, LoggerCallback, Status};
use std::ffi::{CString, c_void};

/// Category for calls that fail (`fmi2Error`, `fmi2Fatal`).
pub const STATUS_ERROR: &str = "logStatusError";
/// Category for `fmi2Warning` and `fmi2Discard`.
pub const STATUS_WARNING: &str = "logStatusWarning";
/// Category for mode changes and FMU-state operations.
pub const EVENTS: &str = "logEvents";
/// Category tracing every call.
pub const CALLS: &str = "logCalls";

/// The categories every FMU of this crate declares, in this order.
pub const CATEGORIES: [&str; 4] = [STATUS_ERROR, STATUS_WARNING, EVENTS, CALLS];

/// An instance's link to the importer's logger.
pub struct Logger {
    callback: Option<LoggerCallback>,
    environment: *mut c_void,
    instance_name: CString,
    /// Enabled flag per entry of [`CATEGORIES`].
    enabled: [bool; CATEGORIES.len()],
}

impl Logger {
    /// A logger for `instance_name`. Errors and warnings are reported from the start, the
    /// debug categories only when `logging_on`.
    pub fn new(
        callbacks: Option<&CallbackFunctions>,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Self {
            callback: callbacks.and_then(|c| c.logger),
            environment: callbacks.map_or(std::ptr::null_mut(), |c| c.component_environment),
            instance_name: c_string(instance_name),
            enabled: [true, true, logging_on, logging_on],
        }
    }

    /// The instance name as given to `fmi2Instantiate`.
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("")
    }

    /// `fmi2SetDebugLogging`: with no categories, switches all of them; otherwise the named
    /// ones. An unknown name is refused and nothing changes.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled = [on; CATEGORIES.len()];
            return Ok(());
        }
        let mut enabled = self.enabled;
        for name in categories {
            let index = CATEGORIES
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| format!("unknown log category {name:?}"))?;
            enabled[index] = on;
        }
        self.enabled = enabled;
        Ok(())
    }

    /// Whether messages of `category` reach the importer.
    pub fn is_enabled(&self, category: &str) -> bool {
        self.callback.is_some()
            && CATEGORIES
                .iter()
                .zip(self.enabled)
                .any(|(c, on)| on && *c == category)
    }

    /// Sends `message` if its category is enabled.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let category = c_string(category);
        let message = c_string(message);
        // SAFETY: `callback` is the importer's logger from fmi2CallbackFunctions; every
        // pointer passed is a valid NUL-terminated string that outlives the call, and the
        // format "%s" consumes exactly the one variadic argument given.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }

    /// Logs an error (category `logStatusError`).
    pub fn error(&self, message: &str) {
        self.log(Status::Error, STATUS_ERROR, message);
    }

    /// Logs a warning or discard (category `logStatusWarning`).
    pub fn warning(&self, status: Status, message: &str) {
        self.log(status, STATUS_WARNING, message);
    }

    /// Logs a mode change or FMU-state operation (category `logEvents`).
    pub fn event(&self, message: &str) {
        self.log(Status::Ok, EVENTS, message);
    }

    /// Traces a call (category `logCalls`); `message` is only built when the category is on.
    pub fn call(&self, message: impl FnOnce() -> String) {
        if self.is_enabled(CALLS) {
            self.log(Status::Ok, CALLS, &message());
        }
    }
}

/// A C string of `text`, with interior NULs replaced so nothing is lost silently.
fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).unwrap_or_default()
}
