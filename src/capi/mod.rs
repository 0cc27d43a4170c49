//! The C ABI (`include/rockcut.h`, generated from this module by cbindgen). Opaque handles with
//! `_new`/`_free`, a `rockcut_status` from every call, a thread-local message for the last
//! failure, outputs written only on success, and no panic across the boundary. Raw pointers
//! become references only through `ffi_ptr`, the one module with `unsafe`.
//!
//! Conventions: SI units; the model is 2D with unit depth, so forces are N and energies J for
//! a 1 m deep slice (see `math::DEPTH_M`). Handles are not thread-safe: use one handle from one
//! thread at a time; different handles may run in different threads at once.
#![allow(non_camel_case_types)]
// For `#[unsafe(no_mangle)]` only: no `unsafe` block lives here (see `ffi_ptr`).
#![allow(unsafe_code)]

mod rig;
mod scene;
mod sweep;

use crate::error::Error;
use crate::ffi_ptr;
use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

pub use rig::*;
pub use scene::*;
pub use sweep::*;

/// Major version of the library and of this header (the C ABI changes only with it).
pub const ROCKCUT_VERSION_MAJOR: u32 = 0;
/// Minor version: additions only.
pub const ROCKCUT_VERSION_MINOR: u32 = 2;
pub const ROCKCUT_VERSION_PATCH: u32 = 0;

/// What a call did. The values are part of the ABI and are never renumbered.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum rockcut_status {
    ROCKCUT_OK = 0,
    /// A required pointer was NULL (or misaligned).
    ROCKCUT_ERR_NULL_POINTER = 1,
    /// A number or string outside its allowed range; the message names the field and the range.
    ROCKCUT_ERR_INVALID_ARGUMENT = 2,
    /// A material name that is neither built in nor a readable file.
    ROCKCUT_ERR_UNKNOWN_MATERIAL = 3,
    /// Malformed scene text, specimen file or saved state.
    ROCKCUT_ERR_PARSE = 4,
    /// A file could not be read or written.
    ROCKCUT_ERR_IO = 5,
    /// The simulation became unstable; the handle refuses to advance further.
    ROCKCUT_ERR_DIVERGED = 6,
    /// A run ended without the result asked for.
    ROCKCUT_ERR_NO_RESULT = 7,
    /// The caller's buffer is too small; the required length was written to the length output.
    ROCKCUT_ERR_BUFFER_TOO_SMALL = 8,
    /// An internal error (a bug) was caught at the boundary; the handle involved is unusable.
    ROCKCUT_ERR_INTERNAL = 9,
    /// A call that the handle's state does not allow now (e.g. a poisoned handle).
    ROCKCUT_ERR_STATE = 10,
}

use rockcut_status::*;

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

/// A failure at the boundary: the status to return and the message to keep.
pub(crate) struct Failure {
    status: rockcut_status,
    message: String,
}

impl Failure {
    pub(crate) fn new(status: rockcut_status, message: impl Into<String>) -> Self {
        Failure {
            status,
            message: message.into(),
        }
    }

    pub(crate) fn null(name: &str) -> Self {
        Failure::new(
            ROCKCUT_ERR_NULL_POINTER,
            format!("`{name}` is NULL or misaligned"),
        )
    }
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        let status = match &e {
            Error::InvalidInput { .. } => ROCKCUT_ERR_INVALID_ARGUMENT,
            Error::Diverged { .. } => ROCKCUT_ERR_DIVERGED,
            Error::UnknownMaterial { .. } => ROCKCUT_ERR_UNKNOWN_MATERIAL,
            Error::Parse { .. } => ROCKCUT_ERR_PARSE,
            Error::Io { .. } => ROCKCUT_ERR_IO,
            Error::NoResult(_) => ROCKCUT_ERR_NO_RESULT,
        };
        Failure::new(status, e.to_string())
    }
}

pub(crate) type CallResult = Result<(), Failure>;

fn set_last_error(message: &str) {
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = text);
}

/// Runs the body of an exported function: its failure, or a caught panic, becomes a status and
/// the thread's last-error message.
pub(crate) fn call(function: &str, body: impl FnOnce() -> CallResult) -> rockcut_status {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => ROCKCUT_OK,
        Ok(Err(failure)) => {
            set_last_error(&format!("{function}: {}", failure.message));
            failure.status
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            set_last_error(&format!("{function}: internal error: {what}"));
            ROCKCUT_ERR_INTERNAL
        }
    }
}

/// Checks an output pointer before any work is done.
pub(crate) fn check_out<T>(ptr: *mut T, name: &str) -> Result<(), Failure> {
    if ptr.is_null() || !ptr.is_aligned() {
        return Err(Failure::null(name));
    }
    Ok(())
}

/// Writes `value` through an output pointer (which may point to uninitialised memory).
pub(crate) fn write_out<T>(ptr: *mut T, value: T, name: &str) -> CallResult {
    ffi_ptr::write(ptr, value).ok_or_else(|| Failure::null(name))
}

/// Copies `items` to the caller's array at `ptr` (which may be uninitialised).
pub(crate) fn write_slice<T: Copy>(ptr: *mut T, items: &[T], name: &str) -> CallResult {
    ffi_ptr::write_slice(ptr, items).ok_or_else(|| Failure::null(name))
}

/// The `&mut T` behind a pointer to a live object the library made (a handle).
pub(crate) fn in_mut<'a, T>(ptr: *mut T, name: &str) -> Result<&'a mut T, Failure> {
    ffi_ptr::read_mut(ptr).ok_or_else(|| Failure::null(name))
}

/// The `&T` behind an input pointer, or a NULL-pointer failure.
pub(crate) fn in_ref<'a, T>(ptr: *const T, name: &str) -> Result<&'a T, Failure> {
    ffi_ptr::read(ptr).ok_or_else(|| Failure::null(name))
}

/// The `len` items at `ptr` (a NULL or misaligned `ptr` is a NULL-pointer failure, a `len` no
/// array can have an invalid argument).
pub(crate) fn in_slice<'a, T>(ptr: *const T, len: usize, name: &str) -> Result<&'a [T], Failure> {
    if ptr.is_null() || !ptr.is_aligned() {
        return Err(Failure::null(name));
    }
    ffi_ptr::read_slice(ptr, len).ok_or_else(|| {
        Failure::new(
            ROCKCUT_ERR_INVALID_ARGUMENT,
            format!("`{name}`: a length of {len} is more than any array holds"),
        )
    })
}

/// A UTF-8 string from a C string; `None` for NULL.
pub(crate) fn in_str(ptr: *const c_char, name: &str) -> Result<Option<String>, Failure> {
    let Some(text) = ffi_ptr::read_c_str(ptr) else {
        return Ok(None);
    };
    text.to_str().map(|s| Some(s.to_string())).map_err(|_| {
        Failure::new(
            ROCKCUT_ERR_INVALID_ARGUMENT,
            format!("`{name}` is not valid UTF-8"),
        )
    })
}

/// The message of the last failed call made from this thread ("" if none). The pointer stays
/// valid until the next failing call in this thread; copy it to keep it.
#[unsafe(no_mangle)]
pub extern "C" fn rockcut_last_error() -> *const c_char {
    // `try_with`: called from a thread-local destructor after ours is gone, it answers "".
    LAST_ERROR
        .try_with(|e| e.borrow().as_ptr())
        .unwrap_or(c"".as_ptr())
}

/// Writes the library's version. Compare `major` with `ROCKCUT_VERSION_MAJOR` from the header
/// you compiled against: a different major version means an incompatible ABI.
#[unsafe(no_mangle)]
pub extern "C" fn rockcut_version(
    major: *mut u32,
    minor: *mut u32,
    patch: *mut u32,
) -> rockcut_status {
    call("rockcut_version", || {
        check_out(major, "major")?;
        check_out(minor, "minor")?;
        check_out(patch, "patch")?;
        write_out(major, ROCKCUT_VERSION_MAJOR, "major")?;
        write_out(minor, ROCKCUT_VERSION_MINOR, "minor")?;
        write_out(patch, ROCKCUT_VERSION_PATCH, "patch")
    })
}

/// The version as "major.minor.patch" (a static string).
#[unsafe(no_mangle)]
pub extern "C" fn rockcut_version_string() -> *const c_char {
    static VERSION: &CStr =
        match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
            Ok(v) => v,
            Err(_) => c"unknown",
        };
    VERSION.as_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_version_constants_are_cargo_s() {
        let cargo: Vec<u32> = env!("CARGO_PKG_VERSION")
            .split('.')
            .map(|p| p.parse().unwrap())
            .collect();
        assert_eq!(
            cargo,
            [
                ROCKCUT_VERSION_MAJOR,
                ROCKCUT_VERSION_MINOR,
                ROCKCUT_VERSION_PATCH
            ]
        );
        let text = ffi_ptr::read_c_str(rockcut_version_string()).unwrap();
        assert_eq!(text.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    }

    #[test]
    fn a_panic_becomes_a_status_and_a_message() {
        let status = call("test_fn", || panic!("boom"));
        assert_eq!(status, ROCKCUT_ERR_INTERNAL);
        let message = ffi_ptr::read_c_str(rockcut_last_error()).unwrap();
        assert!(message.to_str().unwrap().contains("boom"));
    }
}
