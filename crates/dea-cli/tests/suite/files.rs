//! Files in and out, through the `dea` binary: outputs that keep what the path names (a link
//! stays a link, a pipe a pipe, a device a device, a private file private), a directory
//! refused, and inputs read only up to the limit whatever they are. Everything happens in a
//! temporary directory; device nodes are made there with `mknod` when the tests run as root
//! and those cases are skipped otherwise. The system's `/dev` is never written.

#![allow(clippy::unwrap_used, clippy::panic, clippy::expect_used, missing_docs)]

use std::io::Write;
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::Path;
use std::process::{Command, Output, Stdio};

use crate::common;

use common::{PAPER, dea};

/// `dea failure SCENE --output OUT`, the scene written into `dir`.
fn failure_to(dir: &Path, out: &Path) -> Output {
    let scene = dir.join("paper.toml");
    std::fs::write(&scene, PAPER).unwrap();
    dea(&[
        "failure",
        scene.to_str().unwrap(),
        "--output",
        out.to_str().unwrap(),
    ])
}

fn is_result(bytes: &[u8]) -> bool {
    serde_json::from_slice::<serde_json::Value>(bytes).is_ok_and(|v| v["mode"].is_string())
}

/// No temporary file is left in `dir`.
fn no_temporaries(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.ends_with(".tmp"), "left behind: {name}");
    }
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

/// `mknod PATH c MAJOR MINOR`, if the tests run as root.
fn char_device(path: &Path, major: u32, minor: u32) -> bool {
    is_root()
        && Command::new("mknod")
            .arg(path)
            .args(["c", &major.to_string(), &minor.to_string()])
            .status()
            .is_ok_and(|s| s.success())
}

#[test]
fn a_link_stays_a_link_and_its_target_holds_the_result() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("results")).unwrap();
    let target = dir.path().join("results").join("target.json");
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink("results/target.json", &link).unwrap();
    // A dangling link first (the target does not exist yet), then a link to an existing file.
    for _ in 0..2 {
        let out = failure_to(dir.path(), &link);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert!(is_result(&std::fs::read(&target).unwrap()));
    }
    no_temporaries(dir.path());
    no_temporaries(&dir.path().join("results"));
}

#[test]
fn a_private_file_stays_private() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("private.json");
    std::fs::write(&out_path, b"old").unwrap();
    std::fs::set_permissions(&out_path, std::fs::Permissions::from_mode(0o600)).unwrap();
    let out = failure_to(dir.path(), &out_path);
    assert!(out.status.success());
    let meta = std::fs::metadata(&out_path).unwrap();
    assert_eq!(meta.permissions().mode() & 0o777, 0o600);
    assert!(is_result(&std::fs::read(&out_path).unwrap()));
    no_temporaries(dir.path());
}

#[test]
fn a_directory_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("out");
    std::fs::create_dir(&sub).unwrap();
    let out = failure_to(dir.path(), &sub);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("directory"));
    assert!(std::fs::metadata(&sub).unwrap().is_dir());
    no_temporaries(dir.path());
}

#[test]
fn a_pipe_with_a_reader_receives_the_result_and_stays_a_pipe() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let out = failure_to(dir.path(), &fifo);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(is_result(&reader.join().unwrap()));
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    no_temporaries(dir.path());
}

#[test]
fn a_device_is_written_in_place_and_stays_a_device() {
    let dir = tempfile::tempdir().unwrap();
    let null = dir.path().join("null");
    let full = dir.path().join("full");
    if !(char_device(&null, 1, 3) && char_device(&full, 1, 7)) {
        eprintln!("skipped: making device nodes needs root");
        return;
    }
    assert!(failure_to(dir.path(), &null).status.success());
    assert!(
        std::fs::symlink_metadata(&null)
            .unwrap()
            .file_type()
            .is_char_device()
    );
    // A full device: the write fails, is reported, and the node is left as it was.
    let out = failure_to(dir.path(), &full);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot write"));
    assert!(
        std::fs::symlink_metadata(&full)
            .unwrap()
            .file_type()
            .is_char_device()
    );
    no_temporaries(dir.path());
}

#[test]
fn standard_input_is_a_scene_and_endless_input_is_refused_at_the_limit() {
    // `-` reads the scene from standard input.
    let mut child = Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(["failure", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(PAPER.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success() && is_result(&out.stdout));
    // An endless pipe: refused with the limit named, after reading just past it.
    let mut child = Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(["failure", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || {
        let block = [b'#'; 65536];
        // Until dea closes the pipe (a broken pipe ends the loop).
        while stdin.write_all(&block).is_ok() {}
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&dea_scene::scene::MAX_SCENE_BYTES.to_string()),
        "{err}"
    );
}

#[test]
fn an_endless_device_is_refused_at_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let zero = dir.path().join("zero");
    if !char_device(&zero, 1, 5) {
        eprintln!("skipped: making device nodes needs root");
        return;
    }
    let out = dea(&["failure", zero.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("larger than the limit"));
}
