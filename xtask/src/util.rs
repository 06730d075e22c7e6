//! Helpers shared by the subcommands: running commands, the repository root, installing
//! targets and packages, and collecting failures.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Every failure of a subcommand, reported together at the end.
pub type Failures = Vec<String>;

/// The repository root (the parent of `xtask/`).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// `cargo`, as the one running us.
pub fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

/// Runs `cmd` with output shown; on failure records `what` in `failures`.
pub fn step(failures: &mut Failures, what: &str, cmd: &mut Command) -> bool {
    eprintln!("\n==> {what}");
    match cmd.status() {
        Ok(s) if s.success() => true,
        Ok(s) => {
            failures.push(format!("{what} ({s})"));
            false
        }
        Err(e) => {
            failures.push(format!("{what}: cannot start: {e}"));
            false
        }
    }
}

/// Runs `cmd` and captures stdout; `Err` says what went wrong.
pub fn output(cmd: &mut Command) -> Result<String, String> {
    let out = cmd
        .output()
        .map_err(|e| format!("cannot start {cmd:?}: {e}"))?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = err.lines().rev().take(15).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        return Err(format!(
            "{cmd:?} failed ({}):\n{}",
            out.status,
            tail.join("\n")
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Makes sure `rustup` has `target` installed.
pub fn ensure_target(target: &str) -> Result<(), String> {
    let installed = output(Command::new("rustup").args(["target", "list", "--installed"]))?;
    if installed.lines().any(|l| l.trim() == target) {
        return Ok(());
    }
    eprintln!("==> rustup target add {target}");
    output(Command::new("rustup").args(["target", "add", target])).map(|_| ())
}

/// Makes sure `rustup` has `component` installed.
pub fn ensure_component(component: &str) -> Result<(), String> {
    let installed = output(Command::new("rustup").args(["component", "list", "--installed"]))?;
    if installed.lines().any(|l| l.starts_with(component)) {
        return Ok(());
    }
    eprintln!("==> rustup component add {component}");
    output(Command::new("rustup").args(["component", "add", component])).map(|_| ())
}

/// True if `program` is on the PATH.
pub fn have(program: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|d| d.join(program).is_file()))
}

/// Makes sure `program` exists, installing Debian package `package` with apt-get when
/// running as root; otherwise says the exact command to run.
pub fn ensure_program(program: &str, package: &str) -> Result<(), String> {
    if have(program) {
        return Ok(());
    }
    let uid = output(Command::new("id").arg("-u")).unwrap_or_default();
    if uid.trim() != "0" {
        return Err(format!(
            "{program} is missing: run `sudo apt-get update && sudo apt-get install -y {package}`"
        ));
    }
    eprintln!("==> apt-get install -y {package}");
    let _ = output(Command::new("apt-get").arg("update"));
    output(
        Command::new("apt-get")
            .args(["install", "-y", "--no-install-recommends", package])
            .env("DEBIAN_FRONTEND", "noninteractive"),
    )?;
    if have(program) {
        Ok(())
    } else {
        Err(format!(
            "{program} still missing after installing {package}"
        ))
    }
}

/// The host's target triple (`rustc -vV`).
pub fn host_triple() -> Result<String, String> {
    output(Command::new("rustc").arg("-vV"))?
        .lines()
        .find_map(|l| l.strip_prefix("host: ").map(str::to_owned))
        .ok_or_else(|| "rustc -vV names no host".to_owned())
}
