//! Messages to the importer's logger, for either standard, or kept for a
//! host that reads them afterwards (the explorer). The FMI 2.0 logger is
//! printf-like: the message is always passed as the argument of a "%s"
//! format, never as the format itself. The FMI 3.0 logger takes the message
//! as it is.

use crate::error::Error;
use crate::status::Status;
use model_description::interface::LOG_CATEGORIES_ON_BY_DEFAULT;
use model_description::LOG_CATEGORIES;
use std::cell::RefCell;
use std::ffi::{c_char, c_uint, c_void, CString};
use std::rc::Rc;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Warning = 0,
    Error = 1,
    Fatal = 2,
    Validity = 3,
    Events = 4,
    All = 5,
}

const N_CATEGORIES: usize = 6;

/// `fmi2CallbackLogger`: (componentEnvironment, instanceName, status, category, message, ...).
pub type Fmi2LogCallback =
    Option<unsafe extern "C" fn(*mut c_void, *const c_char, c_uint, *const c_char, *const c_char, ...)>;
/// `fmi3LogMessageCallback`: (instanceEnvironment, status, category, message).
pub type Fmi3LogCallback = Option<unsafe extern "C" fn(*mut c_void, c_uint, *const c_char, *const c_char)>;

/// Where messages go: the importer's callback of the standard it uses, or a
/// list the host reads after the call.
#[derive(Clone)]
pub enum Sink {
    Fmi2(Fmi2LogCallback),
    Fmi3(Fmi3LogCallback),
    /// Each message as "[category] text", in the order logged.
    Collect(Rc<RefCell<Vec<String>>>),
}

impl Sink {
    fn is_set(&self) -> bool {
        match self {
            Sink::Fmi2(f) => f.is_some(),
            Sink::Fmi3(f) => f.is_some(),
            Sink::Collect(_) => true,
        }
    }
}

/// A C string from any Rust text: interior NULs become spaces.
pub fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', " ")).unwrap_or_default()
}

#[derive(Clone)]
pub struct Logger {
    sink: Sink,
    environment: *mut c_void,
    instance_name: CString,
    enabled: [bool; N_CATEGORIES],
    category_names: [CString; N_CATEGORIES],
}

impl Logger {
    pub fn new(sink: Sink, environment: *mut c_void, instance_name: &str, debug: bool) -> Self {
        let mut enabled = [false; N_CATEGORIES];
        for (i, on) in enabled.iter_mut().enumerate() {
            *on = debug || i < LOG_CATEGORIES_ON_BY_DEFAULT;
        }
        Self {
            sink,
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
    pub fn set_category(&mut self, name: &str, on: bool) -> Result<(), Error> {
        let index = LOG_CATEGORIES
            .iter()
            .position(|(n, _)| *n == name)
            .ok_or_else(|| Error::UnknownCategory {
                name: name.to_string(),
                declared: category_list(),
            })?;
        self.enabled[index] = on;
        Ok(())
    }

    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category as usize]
    }

    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        if !self.sink.is_set() {
            // No logger from the importer: a message must still reach someone.
            eprintln!(
                "{} [{}] {message}",
                self.instance_name.to_string_lossy(),
                self.category_names[category as usize].to_string_lossy()
            );
            return;
        }
        if let Sink::Collect(list) = &self.sink {
            let name = self.category_names[category as usize].to_string_lossy();
            list.borrow_mut().push(format!("[{name}] {message}"));
            return;
        }
        let text = c_string(message);
        let category_name = self.category_names[category as usize].as_ptr();
        // SAFETY: the callback is the importer's logger, called as its
        // standard prescribes; every pointer passed lives across the call.
        unsafe {
            match &self.sink {
                Sink::Fmi2(Some(callback)) => (*callback)(
                    self.environment,
                    self.instance_name.as_ptr(),
                    status as c_uint,
                    category_name,
                    c"%s".as_ptr(),
                    text.as_ptr(),
                ),
                Sink::Fmi3(Some(callback)) => {
                    (*callback)(self.environment, status as c_uint, category_name, text.as_ptr())
                }
                _ => {}
            }
        }
    }

    pub fn error(&self, message: &str) {
        self.log(Status::Error, Category::Error, message);
    }

    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, Category::Warning, message);
    }

    /// A validity warning: the model is outside the range it is valid in, or a
    /// parameter has no effect (status warning, category logValidity).
    pub fn validity(&self, message: &str) {
        self.log(Status::Warning, Category::Validity, message);
    }

    pub fn event(&self, message: &str) {
        self.log(Status::OK, Category::Events, message);
    }
}

fn category_list() -> String {
    LOG_CATEGORIES.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}
