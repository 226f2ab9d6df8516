//! A full disk (a small tmpfs filled to the last block, in a private mount namespace):
//! every command that writes fails with one line naming the file and "No space left on
//! device", exit status 1 (a runtime failure, not bad input), and leaves the previous
//! output byte-identical with nothing written beside it.

mod common;

use glint_core::testing::repo_dir;
use std::process::Command;

/// Runs `script` as root of a private mount namespace (`unshare`), where it may mount a
/// tmpfs; None when this machine allows no such namespace.
fn in_mount_namespace(script: &str) -> Option<String> {
    let out = Command::new("unshare")
        .args(["--mount", "--map-root-user", "bash", "-c", script])
        .env("NODEVICE_SELECT", "1")
        .output()
        .ok()?;
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    if stdout.contains("NO_TMPFS") || !out.status.success() {
        eprintln!(
            "skipping the full-disk test: no private tmpfs here ({})",
            String::from_utf8_lossy(&out.stderr).trim()
        );
        return None;
    }
    Some(stdout)
}

#[test]
fn a_full_disk_is_a_one_line_runtime_error_and_the_previous_output_stays() {
    let dir = tempfile::tempdir().unwrap();
    let disk = dir.path().join("disk");
    std::fs::create_dir(&disk).unwrap();
    let bin = env!("CARGO_BIN_EXE_glint");
    let map = repo_dir().join("assets/venice_sunset_1k.hdr");
    let map = map.to_str().unwrap();
    // (name, output under the disk, arguments with OUT for the output path)
    let mut cases: Vec<(&str, &str, String)> = vec![
        ("sh", "sh.json", format!("sh {map} --order 8 -q -o OUT")),
        (
            "convert",
            "cross.exr",
            format!("convert {map} OUT --layout cross-horizontal --size 64"),
        ),
        (
            "bake",
            "bundle",
            format!("bake {map} -o OUT --size 16 --samples 8 --lut-size 16 -q"),
        ),
        (
            "prt",
            "teapot.prt",
            "prt teapot --teapot-tess 4 --rays 8 -q -o OUT".into(),
        ),
        (
            "trace",
            "trace.exr",
            "trace --scene paper-glass --size 32x32 --spp 1 -q -o OUT".into(),
        ),
    ];
    if common::renders(dir.path()) {
        cases.push((
            "render",
            "render.png",
            "render --size 32x32 --cube-size 16 --samples 8 -q -o OUT".into(),
        ));
    } else {
        eprintln!("render row skipped: no GPU adapter");
    }
    let d = disk.to_str().unwrap();
    let mut script = format!(
        "set -u\nexport LC_ALL=C\nmount -t tmpfs -o size=1m tmpfs {d} || {{ echo NO_TMPFS; exit 0; }}\n"
    );
    // The previous outputs, then a filler that takes every block left.
    for (_, out, _) in &cases {
        if out.contains('.') {
            script += &format!("printf previous > {d}/{out}\n");
        } else {
            script += &format!("mkdir {d}/{out} && printf previous > {d}/{out}/specular.ktx2\n");
        }
    }
    script += &format!("dd if=/dev/zero of={d}/filler bs=4096 2>/dev/null; sync\n");
    for (name, out, args) in &cases {
        let args = args.replace("OUT", &format!("{d}/{out}"));
        script += &format!(
            "{bin} {args} 2> {d}.err; rc=$?\n\
             echo \"CASE {name} rc=$rc lines=$(wc -l < {d}.err) \
             files=$(ls -A {d} | tr '\\n' ,) \
             previous=$(cat {d}/{out} {d}/{out}/specular.ktx2 2>/dev/null)\"\n\
             echo \"ERR {name} $(head -n 1 {d}.err)\"\n"
        );
    }
    let Some(report) = in_mount_namespace(&script) else {
        return;
    };
    let expected_files: String = {
        let mut names: Vec<&str> = cases.iter().map(|c| c.1).collect();
        names.push("filler");
        names.sort();
        names.iter().map(|n| format!("{n},")).collect()
    };
    for (name, out, _) in &cases {
        let case = report
            .lines()
            .find(|l| l.starts_with(&format!("CASE {name} ")))
            .unwrap_or_else(|| panic!("{name}: no report in\n{report}"));
        let err = report
            .lines()
            .find(|l| l.starts_with(&format!("ERR {name} ")))
            .unwrap();
        assert!(case.contains(" rc=1 "), "{name}: {case}\n{err}");
        assert!(case.contains(" lines=1 "), "{name}: {case}\n{err}");
        assert!(
            err.contains("No space left on device") && err.contains(out),
            "{name}: {err}"
        );
        assert!(
            case.contains(&format!("files={expected_files} ")),
            "{name}: something was left beside the outputs: {case}"
        );
        assert!(case.ends_with("previous=previous"), "{name}: {case}");
    }
}
