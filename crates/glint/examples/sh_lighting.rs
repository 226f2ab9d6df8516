//! SH lighting of an environment map and its error against the brute-force integral.
//!
//! `cargo run --release --example sh_lighting [MAP]` (default: the bundled map).

use glint::core::envmap::{EnvMap, LoadOptions};
use glint::core::reference::error_report;
use std::path::PathBuf;

fn main() -> glint::Result<()> {
    let path = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(glint::scene::builtin::default_environment_path);
    let map = EnvMap::load(&path, LoadOptions::default())?.env;
    let sh = glint::core::sh::project(&map, 2);
    let irradiance = sh.to_irradiance();
    for (name, n) in [
        ("+Y (up)", [0.0, 1.0, 0.0]),
        ("-Y (down)", [0.0, -1.0, 0.0]),
    ] {
        let e = irradiance.eval(n);
        println!("E({name}) = {:.4} {:.4} {:.4}", e[0], e[1], e[2]);
    }
    let report = error_report(&map, &irradiance);
    println!(
        "{}: order-2 SH irradiance vs brute force: mean {:.2}%, max {:.2}% relative error",
        path.display(),
        100.0 * report.mean_rel_error,
        100.0 * report.max_rel_error
    );
    Ok(())
}
