//! Lets this crate's binaries, tests and benchmarks find libmujoco at run
//! time without `LD_LIBRARY_PATH`: an rpath to the folder mujoco-rs's build
//! script links from (`MUJOCO_DYNAMIC_LINK_DIR`, set by `.cargo/config.toml`).

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
    }
}
