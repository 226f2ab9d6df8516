//! `glint bench trace`'s output: the reports of [`glint::bench::trace`] as JSON or text.

use anyhow::Result;
use glint::bench::trace::*;

/// Prints `out` (samples per second) as JSON or as text.
pub fn print(out: &TraceBench, json: bool) -> Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(out)?);
    } else {
        println!(
            "{}: {}x{} at {} spp in {:.2} s: {:.2} M samples/s",
            out.case,
            out.width,
            out.height,
            out.spp,
            out.seconds,
            out.samples_per_s / 1e6
        );
    }
    Ok(())
}

/// Prints `out` (glint against Mitsuba) as JSON or as text.
pub fn print_peer(out: &PeerBench, json: bool) -> Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(out)?);
    } else {
        for c in &out.cases {
            println!(
                "{} ({}x{}, {} spp): glint {:.2} s, rel. variance {:.3e}; Mitsuba {:.2} s ({:.2} s rendering), {:.3e}; efficiency ratio glint/Mitsuba {:.2}",
                c.case, c.width, c.height, c.spp, c.glint.seconds, c.glint.relative_variance,
                c.mitsuba.seconds, c.mitsuba.render_seconds, c.mitsuba.relative_variance, c.ratio
            );
        }
    }
    Ok(())
}
