//! Light extraction on arbitrary small lat-long maps: never a panic, lights with finite
//! positive sizes and finite radiance, and residual + lights = original (the energy
//! identity extraction keeps by construction), within 0.5% of the map's power.
#![no_main]
use glint_core::envmap::{EnvMap, LatLongRows};
use glint_core::lights::{extract_lights, ExtractSettings, LightCount};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() < 3 {
        return;
    }
    let h = 2 + (data[0] as usize % 31);
    let w = 2 * h;
    let count = match data[1] % 9 {
        0 => LightCount::Auto,
        n => LightCount::Count(n as usize),
    };
    let rows = if data[2] & 1 == 0 { LatLongRows::Centre } else { LatLongRows::Poles };
    let body = &data[3..];
    let mut img = glint_core::RgbImage::new(w, h);
    for (i, p) in img.pixels.iter_mut().enumerate() {
        for c in 0..3 {
            let b = body.get((3 * i + c) % body.len().max(1)).copied().unwrap_or(0);
            // 0 .. 2^24: flat skies to suns eight orders of magnitude above them.
            *p.get_mut(c).unwrap() = if b == 0 { 0.0 } else { 2f32.powf(b as f32 / 10.6) - 1.0 };
        }
    }
    let map = EnvMap::latlong(img, rows);
    let e = extract_lights(&map, &ExtractSettings { count, ..Default::default() }).unwrap();
    for l in &e.lights {
        assert!(l.angular_radius > 0.0 && l.angular_radius.is_finite());
        assert!(l.radiance.iter().all(|c| c.is_finite()));
        assert!(l.direction.iter().all(|c| c.is_finite()));
    }
    let lp = e.lights_power();
    for c in 0..3 {
        let o = e.original_power[c];
        let sum = e.residual_power[c] + lp[c];
        assert!((sum - o).abs() <= 0.005 * o.max(1e-30) + 1e-9, "channel {c}: {sum} vs {o}");
    }
});
