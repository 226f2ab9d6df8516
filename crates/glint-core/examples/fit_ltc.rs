//! Fits the LTC tables of both microfacet models and writes crates/glint-core/data/ltc_*.bin
//! (brdf/ltc.rs): `cargo run --release -p glint-core --example fit_ltc [--row J]`.
//! With `--row J` it fits and prints that one row of each table (a timing and a look).

use glint_core::brdf::ltc::{fit_row, fit_table, TABLE_SIZE};
use glint_core::brdf::Distribution;
use std::path::Path;

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    if let Some(k) = args.iter().position(|a| a == "--row") {
        let j: usize = args.get(k + 1).and_then(|s| s.parse().ok()).unwrap_or(16);
        for dist in [Distribution::Beckmann, Distribution::Ggx] {
            let t = std::time::Instant::now();
            let row = fit_row(dist, TABLE_SIZE, j);
            println!(
                "{} row {j}: {:.2} s",
                dist.name(),
                t.elapsed().as_secs_f64()
            );
            for (i, e) in row.iter().enumerate().step_by(8) {
                println!("  {i:2}: {e:?}");
            }
        }
        return Ok(());
    }
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    for dist in [Distribution::Beckmann, Distribution::Ggx] {
        let t = std::time::Instant::now();
        let table = fit_table(dist, TABLE_SIZE);
        let path = dir.join(format!("ltc_{}.bin", dist.name()));
        let tmp = path.with_extension("bin.tmp");
        std::fs::write(&tmp, table.to_bytes())?;
        std::fs::rename(&tmp, &path)?;
        println!(
            "{}: {:.1} s -> {}",
            dist.name(),
            t.elapsed().as_secs_f64(),
            path.display()
        );
    }
    Ok(())
}
