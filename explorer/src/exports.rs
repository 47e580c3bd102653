//! The functions the page calls (explorer/web/model.js), over the module's
//! linear memory: the page allocates with [`mrbd_alloc`], writes names,
//! value references and frequencies there, and reads results and texts
//! where the pointer getters say. Every function that can fail returns a
//! status, 0 for success, and leaves the reason in the handle's text
//! ([`mrbd_text_ptr`], [`mrbd_text_len`]), the instance core's own message.

use crate::session::{Series, Session};
use std::alloc::Layout;

/// Success.
pub const OK: i32 = 0;
/// Refused; the handle's text says why.
pub const ERROR: i32 = 1;
/// No handle (a NULL pointer): nothing to say it in.
pub const NO_HANDLE: i32 = 2;

/// What the page holds between calls: a session and the last result and text.
pub struct Handle {
    /// None if the session could not be made (the text says why).
    session: Option<Session>,
    /// Column-major: the times, then each output, `rows` values each.
    result: Vec<f64>,
    rows: usize,
    text: String,
}

impl Handle {
    fn fail(&mut self, message: String) -> i32 {
        self.text = message;
        ERROR
    }

    fn status(&mut self, r: Result<(), String>) -> i32 {
        match r {
            Ok(()) => OK,
            Err(m) => self.fail(m),
        }
    }

    fn session(&mut self) -> Result<&mut Session, String> {
        match self.session.as_mut() {
            Some(s) => Ok(s),
            None => Err(if self.text.is_empty() {
                "no session".to_string()
            } else {
                self.text.clone()
            }),
        }
    }
}

const ALIGN: usize = 8;

/// `bytes` of memory aligned for f64, or NULL (also for 0 bytes).
#[no_mangle]
pub extern "C" fn mrbd_alloc(bytes: usize) -> *mut u8 {
    match Layout::from_size_align(bytes, ALIGN) {
        // SAFETY: the layout has a non-zero size.
        Ok(layout) if bytes > 0 => unsafe { std::alloc::alloc(layout) },
        _ => std::ptr::null_mut(),
    }
}

/// # Safety
/// `ptr` is NULL or came from `mrbd_alloc(bytes)` and is not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn mrbd_free(ptr: *mut u8, bytes: usize) {
    if ptr.is_null() {
        return;
    }
    if let Ok(layout) = Layout::from_size_align(bytes, ALIGN) {
        unsafe { std::alloc::dealloc(ptr, layout) };
    }
}

/// A new session with MRBDHalfCar's start values; never NULL. If the
/// instance could not be made, every call on it fails with the reason.
#[no_mangle]
pub extern "C" fn mrbd_new() -> *mut Handle {
    let (session, text) = match Session::new() {
        Ok(s) => (Some(s), String::new()),
        Err(m) => (None, m),
    };
    Box::into_raw(Box::new(Handle {
        session,
        result: Vec::new(),
        rows: 0,
        text,
    }))
}

/// # Safety
/// `h` is NULL or came from `mrbd_new` and is not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn mrbd_delete(h: *mut Handle) {
    if !h.is_null() {
        drop(unsafe { Box::from_raw(h) });
    }
}

/// # Safety
/// `ptr` is NULL only with `n` = 0, else it points at `n` initialised values.
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> &'a [T] {
    if n == 0 || ptr.is_null() {
        &[]
    } else {
        unsafe { std::slice::from_raw_parts(ptr, n) }
    }
}

/// Sets the variable called `name` (UTF-8, `name_len` bytes) to `value` (SI;
/// a whole number for an Integer or Enumeration).
///
/// # Safety
/// `h` is NULL or a live handle; `name` points at `name_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn mrbd_set_by_name(h: *mut Handle, name: *const u8, name_len: usize, value: f64) -> i32 {
    let Some(h) = (unsafe { h.as_mut() }) else {
        return NO_HANDLE;
    };
    let r = match std::str::from_utf8(unsafe { slice(name, name_len) }) {
        Ok(name) => h.session().and_then(|s| s.set_by_name(name, value)),
        Err(_) => Err("the variable name is not UTF-8".to_string()),
    };
    h.status(r)
}

/// Sets the variable of value reference `vr` to `value`, as [`mrbd_set_by_name`].
///
/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn mrbd_set_by_vr(h: *mut Handle, vr: u32, value: f64) -> i32 {
    let Some(h) = (unsafe { h.as_mut() }) else {
        return NO_HANDLE;
    };
    let r = h.session().and_then(|s| s.set(vr, value));
    h.status(r)
}

/// Runs from t = 0 to `stop_time`, one step per `interval`, reading the Real
/// variables of the `n` value references at `vrs` at t = 0 and after each
/// step. The result: [`mrbd_result_rows`] rows, at [`mrbd_result_ptr`].
///
/// # Safety
/// `h` is NULL or a live handle; `vrs` points at `n` value references.
#[no_mangle]
pub unsafe extern "C" fn mrbd_run(h: *mut Handle, stop_time: f64, interval: f64, vrs: *const u32, n: usize) -> i32 {
    let Some(h) = (unsafe { h.as_mut() }) else {
        return NO_HANDLE;
    };
    let outputs = unsafe { slice(vrs, n) };
    let r = h.session().and_then(|s| s.run(stop_time, interval, outputs));
    match r {
        Ok(Series { time, values }) => {
            h.rows = time.len();
            h.result = time;
            h.result.reserve_exact(h.rows * values.len());
            for column in values {
                h.result.extend_from_slice(&column);
            }
            OK
        }
        Err(m) => {
            h.rows = 0;
            h.result = Vec::new();
            h.fail(m)
        }
    }
}

/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn mrbd_result_ptr(h: *const Handle) -> *const f64 {
    unsafe { h.as_ref() }.map_or(std::ptr::null(), |h| h.result.as_ptr())
}

/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn mrbd_result_rows(h: *const Handle) -> usize {
    unsafe { h.as_ref() }.map_or(0, |h| h.rows)
}

/// |T_b(f)| of the configuration as set (session::Session::transmissibility)
/// at the `n` frequencies [Hz] at `f`, written to `out` (`n` values).
///
/// # Safety
/// `h` is NULL or a live handle; `f` and `out` point at `n` values each.
#[no_mangle]
pub unsafe extern "C" fn mrbd_transmissibility(h: *mut Handle, f: *const f64, n: usize, out: *mut f64) -> i32 {
    let Some(h) = (unsafe { h.as_mut() }) else {
        return NO_HANDLE;
    };
    let frequencies = unsafe { slice(f, n) };
    let r = h.session().and_then(|s| s.transmissibility(frequencies));
    match r {
        Ok(values) if n == 0 || !out.is_null() => {
            for (i, x) in values.into_iter().enumerate() {
                unsafe { out.add(i).write(x) };
            }
            OK
        }
        Ok(_) => h.fail("the output pointer is NULL".to_string()),
        Err(m) => h.fail(m),
    }
}

/// Puts the messages logged so far into the handle's text, as a JSON array of strings.
///
/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn mrbd_messages(h: *mut Handle) -> i32 {
    let Some(h) = (unsafe { h.as_mut() }) else {
        return NO_HANDLE;
    };
    let messages = h.session.as_ref().map(|s| s.messages()).unwrap_or_default();
    h.text = crate::table::string_array_json(&messages);
    OK
}

/// Puts MRBDHalfCar's variable table into the handle's text, as JSON (table.rs).
///
/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn mrbd_variables(h: *mut Handle) -> i32 {
    let Some(h) = (unsafe { h.as_mut() }) else {
        return NO_HANDLE;
    };
    h.text = crate::table::variables_json();
    OK
}

/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn mrbd_text_ptr(h: *const Handle) -> *const u8 {
    unsafe { h.as_ref() }.map_or(std::ptr::null(), |h| h.text.as_ptr())
}

/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn mrbd_text_len(h: *const Handle) -> usize {
    unsafe { h.as_ref() }.map_or(0, |h| h.text.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(h: *const Handle) -> String {
        unsafe { String::from_utf8_lossy(slice(mrbd_text_ptr(h), mrbd_text_len(h))).into_owned() }
    }

    #[test]
    fn a_run_through_the_exports_gives_column_major_results() {
        let h = mrbd_new();
        let name = b"speed";
        unsafe {
            assert_eq!(mrbd_set_by_name(h, name.as_ptr(), name.len(), 5.0), OK);
            let vrs = [model_description::HALF_CAR
                .variables
                .iter()
                .position(|v| v.name == "battery.z")
                .unwrap() as u32];
            assert_eq!(mrbd_run(h, 0.01, 0.005, vrs.as_ptr(), 1), OK);
            assert_eq!(mrbd_result_rows(h), 3);
            let all = slice(mrbd_result_ptr(h), 6);
            assert_eq!(&all[..3], &[0.0, 0.005, 0.01]);
            assert_eq!(mrbd_messages(h), OK);
            assert_eq!(text(h), "[]");
            mrbd_delete(h);
        }
    }

    #[test]
    fn failures_come_back_as_statuses_with_the_message() {
        unsafe {
            assert_eq!(mrbd_set_by_vr(std::ptr::null_mut(), 0, 1.0), NO_HANDLE);
            assert_eq!(mrbd_run(std::ptr::null_mut(), 1.0, 0.1, std::ptr::null(), 0), NO_HANDLE);
            let h = mrbd_new();
            let bad = [0xff_u8, 0xfe];
            assert_eq!(mrbd_set_by_name(h, bad.as_ptr(), bad.len(), 1.0), ERROR);
            assert_eq!(text(h), "the variable name is not UTF-8");
            assert_eq!(mrbd_set_by_vr(h, 1_000_000, 1.0), ERROR);
            assert_eq!(text(h), "unknown value reference 1000000");
            assert_eq!(mrbd_run(h, 1.0, 0.0, std::ptr::null(), 0), ERROR);
            assert!(text(h).contains("output interval"), "{}", text(h));
            assert_eq!(mrbd_result_rows(h), 0);
            let f = [1.0];
            assert_eq!(mrbd_transmissibility(h, f.as_ptr(), 1, std::ptr::null_mut()), ERROR);
            mrbd_delete(h);
            mrbd_free(mrbd_alloc(24), 24);
            assert!(mrbd_alloc(0).is_null());
        }
    }
}
