//! fmi2SetDebugLogging / fmi3SetDebugLogging once the frame has checked the
//! instance: no categories means all of them.

use super::ptr;
use crate::error::{Error, Result};
use crate::logger::Logger;
use std::ffi::c_char;

/// # Safety
/// `categories` must be NULL or point at `n` pointers, each NULL or a NUL-terminated string.
pub unsafe fn set_debug_logging(
    logger: &mut Logger,
    on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Result<()> {
    let names = unsafe { ptr::slice(categories, n, "categories") }?;
    if names.is_empty() {
        logger.set_all(on);
    }
    for &name in names {
        let name = unsafe { ptr::text(name) }.ok_or(Error::NullCategory)?;
        logger.set_category(&name, on)?;
    }
    Ok(())
}
