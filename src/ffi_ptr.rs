//! The raw-pointer primitives both C boundaries (`capi`, `fmi2`) are built on: every pointer a
//! host passes is checked for NULL and alignment here, and this is where the promises the
//! headers ask of the caller turn into references. Each returns `None` for a pointer it refuses.
#![allow(unsafe_code)]

use std::ffi::{CStr, c_char};

fn usable<T>(ptr: *const T) -> bool {
    !ptr.is_null() && ptr.is_aligned()
}

/// The `&T` behind an input pointer.
pub(crate) fn read<'a, T>(ptr: *const T) -> Option<&'a T> {
    // SAFETY: non-NULL and aligned; the caller promises a valid, initialised T for the call.
    usable(ptr).then(|| unsafe { &*ptr })
}

/// A copy of a struct of which the caller may know only the first `len` bytes (an older
/// layout that later fields were appended to): those bytes over `base`, the rest of `base`
/// kept. For plain-data structs only (integers, floats, raw pointers: any bytes are a value),
/// with `len` the size of one of the struct's earlier layouts.
pub(crate) fn read_prefix<T: Copy>(ptr: *const T, len: usize, base: T) -> Option<T> {
    if !usable(ptr) || len > std::mem::size_of::<T>() {
        return None;
    }
    let mut value = base;
    // SAFETY: non-NULL and aligned; the caller promises a struct of `len` bytes at `ptr` (its
    // padding may be uninitialised, which plain data tolerates); `len` fits in a T, and
    // `T: Copy`, so overwriting the bytes of `value` drops nothing.
    unsafe { std::ptr::copy_nonoverlapping(ptr.cast::<u8>(), (&raw mut value).cast::<u8>(), len) };
    Some(value)
}

/// Writes the first `len` bytes of `value` to a caller's struct that may be an older, shorter
/// layout of `T` (plain data, as for `read_prefix`); the caller's bytes past `len` are not
/// touched.
pub(crate) fn write_prefix<T: Copy>(ptr: *mut T, value: &T, len: usize) -> Option<()> {
    if !usable(ptr) || len > std::mem::size_of::<T>() {
        return None;
    }
    // SAFETY: non-NULL and aligned; the caller promises room for `len` bytes at `ptr`, which
    // nothing else accesses during the call; `len` fits in a T, so the source is in bounds.
    unsafe {
        std::ptr::copy_nonoverlapping((&raw const *value).cast::<u8>(), ptr.cast::<u8>(), len)
    };
    Some(())
}

/// The `&mut T` behind a pointer to a live object this library made (a handle).
pub(crate) fn read_mut<'a, T>(ptr: *mut T) -> Option<&'a mut T> {
    // SAFETY: non-NULL and aligned; the caller promises an object this library made and still
    // owns, which no other thread uses during the call.
    usable(ptr).then(|| unsafe { &mut *ptr })
}

/// The `len` items at `ptr` (any pointer, even NULL, for `len` 0); `None` also for a `len` no
/// array can have (more than `isize::MAX` bytes).
pub(crate) fn read_slice<'a, T>(ptr: *const T, len: usize) -> Option<&'a [T]> {
    if len == 0 {
        return Some(&[]);
    }
    if len.checked_mul(size_of::<T>().max(1))? > isize::MAX as usize {
        return None;
    }
    // SAFETY: non-NULL and aligned; the caller promises `len` initialised items at `ptr`, not
    // written to during the call.
    usable(ptr).then(|| unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// Writes `value` through an output pointer that may point to uninitialised memory.
pub(crate) fn write<T>(ptr: *mut T, value: T) -> Option<()> {
    // SAFETY: non-NULL and aligned; the caller promises room for a T that nothing else
    // accesses during the call; `write` neither reads nor drops the old contents.
    usable(ptr).then(|| unsafe { ptr.write(value) })
}

/// Copies `items` to the caller's array at `ptr`, which must have room for all of them.
pub(crate) fn write_slice<T: Copy>(ptr: *mut T, items: &[T]) -> Option<()> {
    if items.is_empty() {
        return Some(());
    }
    // SAFETY: non-NULL and aligned; the caller promises room for `items.len()` items at `ptr`
    // (the callers check the capacity they were given first), not overlapping our memory.
    usable(ptr).then(|| unsafe { std::ptr::copy_nonoverlapping(items.as_ptr(), ptr, items.len()) })
}

/// The NUL-terminated string at `ptr`.
pub(crate) fn read_c_str<'a>(ptr: *const c_char) -> Option<&'a CStr> {
    // SAFETY: non-NULL; the caller promises a NUL-terminated string valid during the call.
    (!ptr.is_null()).then(|| unsafe { CStr::from_ptr(ptr) })
}

/// Drops a `Box<T>` made by `Box::into_raw`.
pub(crate) fn release<T>(ptr: *mut T) {
    if usable(ptr) {
        // SAFETY: the callers pass only pointers they made with Box::into_raw and have just
        // marked as released (removed from a registry of live objects, or their live tag
        // cleared), so each is released once.
        drop(unsafe { Box::from_raw(ptr) });
    }
}
