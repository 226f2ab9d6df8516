//! `glint bench bake`'s output: the report of [`glint::bench::bake`] as JSON or text.

use anyhow::Result;
use glint::bench::bake::*;

/// Prints `out` as JSON or as text.
pub fn print(out: &BakeBench, json: bool) -> Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "bake of {} to a {}² cube, at most {} samples (error target {}: {:?} per level), {}² DFG (median of {})",
            out.input, out.size, out.samples, out.sample_error, out.samples_per_level, out.lut_size, out.reps
        );
        println!("  SH {:.1} ms, SH report {:.1} ms, irradiance {:.1} ms, specular {:.1} ms, DFG {:.1} ms; total {:.1} ms",
            out.sh_ms, out.report_ms, out.irradiance_ms, out.specular_ms, out.dfg_ms, out.total_ms);
        println!(
            "  specular vs brute force: mean {:.3}%, max {:.3}% ({} texels)",
            100.0 * out.accuracy.mean_rel_error,
            100.0 * out.accuracy.max_rel_error,
            out.accuracy.texels
        );
        match &out.peer {
            Some(p) => {
                println!("  peer `{}`: {:.1} ms → glint is {:.1}× faster", p.command, p.total_ms, p.speedup);
                if let Some(a) = p.accuracy {
                    println!("  peer specular vs brute force: mean {:.3}%, max {:.3}% ({} texels)", 100.0 * a.mean_rel_error, 100.0 * a.max_rel_error, a.texels);
                }
            }
            None => println!("  peer: not measured (install with `cargo install forge-ibl-bake` and pass --peer)"),
        }
    }
    Ok(())
}
