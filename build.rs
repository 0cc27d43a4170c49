//! Names the C library by its ABI's major version (soname `librockcut.so.<major>`), as a shared
//! library on Linux should be: a program linked against it loads any later library of that major
//! version, the C ABI changing only with it (docs/c-api.md), and never one of another.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let major = std::env::var("CARGO_PKG_VERSION_MAJOR").expect("cargo sets the version");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,librockcut.so.{major}");
    }
}
