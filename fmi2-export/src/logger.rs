//! Logging through the master's `fmi2CallbackLogger`.
#![allow(non_upper_case_globals)] // the FMI constants keep the standard's names

use crate::abi::*;
use crate::description::LOG_CATEGORIES;
use std::ffi::CString;

/// Index into [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Category {
    pub fn for_status(s: fmi2Status) -> Category {
        match s {
            fmi2Warning => Category::Warning,
            fmi2Discard => Category::Discard,
            fmi2Error => Category::Error,
            fmi2Fatal => Category::Fatal,
            _ => Category::Events,
        }
    }
}

/// The master's logger and what it asked to hear.
///
/// Rule (one place): status messages (warning, discard, error, fatal) are always passed on unless
/// the master switched their category off by name with `fmi2SetDebugLogging`; `logEvents`
/// (the trace of calls) is passed on only while debug logging is on.
pub struct Logger {
    callback: fmi2CallbackLogger,
    env: fmi2ComponentEnvironment,
    name: CString,
    pub logging_on: bool,
    pub enabled: [bool; LOG_CATEGORIES.len()],
}

fn cstring_lossy(s: &str) -> CString {
    CString::new(s.replace('\0', "?")).unwrap_or_default()
}

impl Logger {
    pub fn new(callback: fmi2CallbackLogger, env: fmi2ComponentEnvironment, name: &str, logging_on: bool) -> Self {
        Logger { callback, env, name: cstring_lossy(name), logging_on, enabled: [true; LOG_CATEGORIES.len()] }
    }

    pub fn name(&self) -> &str {
        self.name.to_str().unwrap_or("")
    }

    fn wanted(&self, cat: Category) -> bool {
        match cat {
            Category::Events => self.logging_on && self.enabled[cat as usize],
            _ => self.enabled[cat as usize],
        }
    }

    pub fn log(&self, status: fmi2Status, cat: Category, msg: &str) {
        let Some(cb) = self.callback else { return };
        if !self.wanted(cat) {
            return;
        }
        let category = cstring_lossy(LOG_CATEGORIES[cat as usize].0);
        let message = cstring_lossy(msg);
        // The message goes in as the argument of "%s", never as the format itself, so a '%' in
        // it reaches the master intact.
        unsafe {
            cb(self.env, self.name.as_ptr(), status, category.as_ptr(), c"%s".as_ptr(), message.as_ptr());
        }
    }

    pub fn event(&self, msg: &str) {
        if self.wanted(Category::Events) {
            self.log(fmi2OK, Category::Events, msg);
        }
    }

    pub fn status(&self, status: fmi2Status, msg: &str) {
        self.log(status, Category::for_status(status), msg);
    }

    /// `fmi2SetDebugLogging`: with no categories, switch debug logging on or off; with categories,
    /// switch just those. Returns the name of an unknown category, if any.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.logging_on = on;
            return Ok(());
        }
        for c in categories {
            if !LOG_CATEGORIES.iter().any(|(n, _)| n == c) {
                return Err(c.to_string());
            }
        }
        for c in categories {
            let k = LOG_CATEGORIES.iter().position(|(n, _)| n == c).unwrap_or(0);
            self.enabled[k] = on;
        }
        if on {
            self.logging_on = true;
        }
        Ok(())
    }
}
