//! Compiles the Bullet facade (src/bullet/bullet.cc) and its cxx bridge, with
//! Bullet's compile and link flags taken from `pkg-config bullet` (Debian's
//! libbullet-dev).

use std::process::Command;

fn pkg_config(args: &[&str]) -> Vec<String> {
    let out = Command::new("pkg-config")
        .args(args)
        .arg("bullet")
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run pkg-config (install pkg-config and libbullet-dev): {e}")
        });
    if !out.status.success() {
        panic!(
            "pkg-config {} bullet failed (is libbullet-dev installed?): {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(str::to_owned)
        .collect()
}

fn main() {
    let mut build = cxx_build::bridge("src/bullet/bridge.rs");
    build
        .file("src/bullet/bullet.cc")
        .include("include")
        .std("c++17");
    for flag in pkg_config(&["--cflags"]) {
        if let Some(dir) = flag.strip_prefix("-I") {
            build.include(dir);
        } else if let Some(def) = flag.strip_prefix("-D") {
            // Keeps BT_USE_DOUBLE_PRECISION in step with the installed library.
            match def.split_once('=') {
                Some((k, v)) => build.define(k, v),
                None => build.define(def, None),
            };
        } else {
            build.flag(&flag);
        }
    }
    // Bullet's headers trip -Wunused-parameter and friends; they are not ours.
    build.flag_if_supported("-Wno-unused-parameter");
    build.compile("pro_dueling_bullet");
    // cxx-build leaves OUT_DIR/cxxbridge/crate/pro_dueling as a symlink back
    // to this package's root. roslaunch and rostest look up node and test
    // files by walking the package folder with os.walk(followlinks=True), so
    // that link makes them recurse through target/ dozens of levels deep
    // (exponentially once debug and release are both built), and rostest then
    // finds "several" copies of every .test file. Nothing needs the link after
    // compiling: our headers are found through include/.
    if let Some(out) = std::env::var_os("OUT_DIR") {
        let link = std::path::Path::new(&out).join("cxxbridge/crate/pro_dueling");
        if link.is_symlink() {
            let _ = std::fs::remove_file(&link);
        }
    }

    for flag in pkg_config(&["--libs"]) {
        if let Some(dir) = flag.strip_prefix("-L") {
            println!("cargo:rustc-link-search=native={dir}");
        } else if let Some(lib) = flag.strip_prefix("-l") {
            println!("cargo:rustc-link-lib={lib}");
        }
    }
    for f in [
        "src/bullet/bridge.rs",
        "src/bullet/bullet.cc",
        "include/pro_dueling/bullet.h",
    ] {
        println!("cargo:rerun-if-changed={f}");
    }
}
