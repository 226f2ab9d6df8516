//! Byte-identical outputs across refactors: a few commands' outputs hashed (SHA-256) and
//! compared with the hashes recorded in tests/golden/outputs.sha256 before the crate
//! layout changed. A change of numbers is a change of behaviour and must be
//! deliberate: re-record with `GLINT_GOLDEN_RECORD=1 cargo test --release -p glint --test
//! golden` and say why in the commit.
//!
//! The real-time render depends on the adapter and its driver build; its hash is compared
//! only on the adapter it was recorded on (named in the file with the installed Debian
//! build of mesa-vulkan-drivers, where dpkg knows one: Mesa 22.3.6-1+deb12u1 and +deb12u2
//! both call themselves "llvmpipe (LLVM 15.0.6, 256 bits)" and differ in the last bits),
//! and skipped with a message elsewhere. One key may carry several hashes. Re-recording
//! keeps only the hash of the adapter at hand.

mod common;
use common::glint;

use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn run_ok(args: &[&str]) -> Vec<u8> {
    let out = glint(args);
    assert!(
        out.status.success(),
        "glint {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn hash_file(p: &Path) -> String {
    sha256(&std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
}

fn record_file() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden/outputs.sha256")
}

fn map() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/venice_sunset_1k.hdr")
        .display()
        .to_string()
}

/// The CPU outputs: SH JSON, bake KTX2 files, a seeded trace EXR, a PRT file.
fn cpu_outputs(dir: &Path) -> BTreeMap<String, String> {
    let mut h = BTreeMap::new();
    let d = |n: &str| dir.join(n).display().to_string();
    let map = map();
    // sh.json's "input" is the path as given: use the same relative spelling everywhere.
    let sh = run_ok(&["sh", &map, "--format", "json", "--order", "4", "-q"]);
    let sh = String::from_utf8(sh).unwrap().replace(&map, "MAP");
    h.insert("sh.json".into(), sha256(sh.as_bytes()));
    run_ok(&[
        "bake",
        &map,
        "-o",
        &d("bundle"),
        "--size",
        "32",
        "--samples",
        "64",
        "--lut-size",
        "32",
        "--irradiance-size",
        "8",
        "-q",
    ]);
    for f in ["specular.ktx2", "irradiance.ktx2", "dfg.ktx2", "dfg.exr"] {
        h.insert(format!("bake/{f}"), hash_file(&dir.join("bundle").join(f)));
    }
    run_ok(&[
        "trace",
        "--scene",
        "paper",
        "--env",
        &map,
        "--size",
        "48x27",
        "--spp",
        "8",
        "--seed",
        "7",
        "-q",
        "-o",
        &d("trace.exr"),
    ]);
    h.insert("trace.exr".into(), hash_file(&dir.join("trace.exr")));
    run_ok(&[
        "prt",
        "teapot",
        "--teapot-tess",
        "6",
        "--rays",
        "64",
        "--mode",
        "interreflected",
        "--bounces",
        "1",
        "-q",
        "-o",
        &d("teapot.prt"),
    ]);
    h.insert("teapot.prt".into(), hash_file(&dir.join("teapot.prt")));
    h
}

/// The real-time EXR and the adapter that rendered it; None without an adapter.
fn realtime_output(dir: &Path) -> Option<(String, String)> {
    let out_path = dir.join("realtime.exr").display().to_string();
    let out = glint(&[
        "render",
        "--scene",
        "paper",
        "--env",
        &map(),
        "--size",
        "96x54",
        "--cube-size",
        "16",
        "--samples",
        "16",
        "--json",
        "-o",
        &out_path,
    ]);
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true and the GPU renderer fails: {err}"
        );
        eprintln!("skipping the real-time hash: {err}");
        return None;
    }
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut adapter = format!(
        "{} ({})",
        j["adapter"].as_str().unwrap_or("?"),
        j["backend"].as_str().unwrap_or("?")
    );
    if let Some(build) = mesa_build() {
        adapter += &format!(" mesa {build}");
    }
    Some((hash_file(Path::new(&out_path)), adapter))
}

/// The installed Debian build of Mesa's Vulkan drivers (`dpkg-query`), where there is
/// one: builds that name their adapter alike render differently in the last bits.
fn mesa_build() -> Option<String> {
    let out = std::process::Command::new("dpkg-query")
        .args(["-W", "-f", "${Version}", "mesa-vulkan-drivers"])
        .output()
        .ok()?;
    let v = String::from_utf8(out.stdout).ok()?;
    (out.status.success() && !v.trim().is_empty()).then(|| v.trim().to_string())
}

#[test]
fn outputs_are_byte_identical_to_the_recorded_ones() {
    let dir = tempfile::tempdir().unwrap();
    let got = cpu_outputs(dir.path());
    let realtime = realtime_output(dir.path());
    let text = std::fs::read_to_string(record_file()).expect("tests/golden/outputs.sha256");
    let mut want: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let (hash, name) = line.split_once("  ").expect("'<sha256>  <name>' lines");
        want.entry(name.to_string())
            .or_default()
            .push(hash.to_string());
    }
    if std::env::var("GLINT_GOLDEN_RECORD").as_deref() == Ok("1") {
        let mut lines: Vec<(String, String)> =
            got.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
        // The other adapters' real-time hashes stay; this adapter's is replaced.
        let this = realtime.as_ref().map(|(_, a)| format!("realtime.exr@{a}"));
        for (name, hashes) in &want {
            if name.starts_with("realtime.exr@") && Some(name) != this.as_ref() {
                lines.extend(hashes.iter().map(|h| (name.clone(), h.clone())));
            }
        }
        if let Some((hash, adapter)) = &realtime {
            lines.push((format!("realtime.exr@{adapter}"), hash.clone()));
        }
        lines.sort();
        let text: String = lines.iter().map(|(k, v)| format!("{v}  {k}\n")).collect();
        std::fs::write(record_file(), text).unwrap();
        eprintln!("recorded {}", record_file().display());
        return;
    }
    for (name, hash) in &got {
        assert_eq!(
            want.get(name).map(|h| &h[..]),
            Some(std::slice::from_ref(hash)),
            "{name} differs from the recorded output"
        );
    }
    let recorded: Vec<_> = want
        .keys()
        .filter(|k| k.starts_with("realtime.exr@"))
        .collect();
    if let Some((hash, adapter)) = realtime {
        let key = format!("realtime.exr@{adapter}");
        match want.get(&key) {
            Some(w) => assert!(
                w.contains(&hash),
                "{key} differs from the recorded output: {hash}, recorded {w:?}"
            ),
            None => eprintln!(
                "skipping the real-time hash: recorded on {recorded:?}, this adapter is {adapter}"
            ),
        }
    }
}
