// The engine feature links Intel's ISPC texture compressor and Khronos' libktx, both C++.
fn main() {
    if std::env::var_os("CARGO_FEATURE_ENGINE").is_some() {
        println!("cargo:rustc-link-lib=dylib=stdc++");
    }
}
