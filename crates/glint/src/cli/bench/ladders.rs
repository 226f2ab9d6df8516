//! `glint bench ladders`'s output: the report of [`glint::bench::ladders`] as JSON or text.

use anyhow::Result;
use glint::bench::ladders::*;

/// Prints `out` as JSON or as text.
pub fn print(out: &LaddersBench, json: bool) -> Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "{}² GGX bakes of {} ({} samples), {} directions, perceptual r = 0.05 … 1:",
            out.size, out.map, out.samples, out.directions
        );
        println!(
            "{:<22} {:<20} {:>6} {:>9} {:>9} {:>9}",
            "peer", "ladder", "levels", "last face", "mean err", "max err"
        );
        for p in &out.peers {
            println!(
                "{:<22} {:<20} {:>6} {:>9} {:>8.2}% {:>8.2}%",
                p.peer,
                p.ladder,
                p.levels,
                format!("{}²", p.last_face),
                p.mean_rel_error * 100.0,
                p.max_rel_error * 100.0
            );
        }
        println!("mean relative error per perceptual roughness:");
        print!("{:<22}", "r");
        for r in &out.roughness {
            print!(" {r:>5.2}");
        }
        println!();
        for p in &out.peers {
            print!("{:<22}", p.peer);
            for e in &p.by_roughness {
                print!(" {:>5.1}", e * 100.0);
            }
            println!();
        }
    }
    Ok(())
}
