//! Messages to the importer's logger. The message is always passed as the
//! argument of a "%s" format, never as the format itself.

use super::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};
use model_description::interface::LOG_CATEGORIES_ON_BY_DEFAULT;
use model_description::LOG_CATEGORIES;
use std::ffi::CString;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Warning = 0,
    Error = 1,
    Fatal = 2,
    Events = 3,
    All = 4,
}

const N_CATEGORIES: usize = 5;

/// A C string from any Rust text: interior NULs become spaces.
pub fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', " ")).unwrap_or_default()
}

#[derive(Clone)]
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; N_CATEGORIES],
    category_names: [CString; N_CATEGORIES],
}

impl Logger {
    pub fn new(callback: fmi2CallbackLogger, environment: fmi2ComponentEnvironment, instance_name: &str, debug: bool) -> Self {
        let mut enabled = [false; N_CATEGORIES];
        for (i, on) in enabled.iter_mut().enumerate() {
            *on = debug || i < LOG_CATEGORIES_ON_BY_DEFAULT;
        }
        Self {
            callback,
            environment,
            instance_name: c_string(instance_name),
            enabled,
            category_names: std::array::from_fn(|i| c_string(LOG_CATEGORIES.get(i).map_or("logAll", |c| c.0))),
        }
    }

    /// Turns every category on or off. Errors and fatal errors are not debug
    /// output and stay on regardless.
    pub fn set_all(&mut self, on: bool) {
        self.enabled = [on; N_CATEGORIES];
        self.enabled[Category::Error as usize] = true;
        self.enabled[Category::Fatal as usize] = true;
    }

    /// Turns one category, by its declared name, on or off.
    pub fn set_category(&mut self, name: &str, on: bool) -> Result<(), String> {
        let index = LOG_CATEGORIES
            .iter()
            .position(|(n, _)| *n == name)
            .ok_or_else(|| format!("unknown log category \"{name}\"; declared: {}", category_list()))?;
        self.enabled[index] = on;
        Ok(())
    }

    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category as usize]
    }

    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let Some(callback) = self.callback else {
            // No logger from the importer: a message must still reach someone.
            eprintln!("{} [{}] {message}", self.instance_name.to_string_lossy(), self.category_names[category as usize].to_string_lossy());
            return;
        };
        let text = c_string(message);
        // SAFETY: the callback is the importer's logger, called as the
        // standard prescribes; every pointer passed lives across the call.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status as std::ffi::c_int,
                self.category_names[category as usize].as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }

    pub fn error(&self, message: &str) {
        self.log(fmi2Status::Error, Category::Error, message);
    }

    pub fn warning(&self, message: &str) {
        self.log(fmi2Status::Warning, Category::Warning, message);
    }

    pub fn event(&self, message: &str) {
        self.log(fmi2Status::OK, Category::Events, message);
    }
}

fn category_list() -> String {
    LOG_CATEGORIES.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}
