//! `glint bench sh`'s output: the report of [`glint::bench::sh`] as JSON or text.

use anyhow::Result;
use glint::bench::sh::*;

/// Prints `out` as JSON or as text.
pub fn print(out: &ShBench, json: bool) -> Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(out)?);
    } else {
        println!(
            "SH projection vs streaming sum ({} threads, median of {})",
            out.threads, out.reps
        );
        println!(
            "{:>10} {:>6} {:>12} {:>12} {:>7}",
            "size", "order", "project ms", "stream ms", "ratio"
        );
        for c in &out.cases {
            println!(
                "{:>10} {:>6} {:>12.3} {:>12.3} {:>7.2}",
                format!("{}x{}", c.width, c.height),
                c.order,
                c.project_ms,
                c.stream_ms,
                c.ratio
            );
        }
    }
    Ok(())
}
