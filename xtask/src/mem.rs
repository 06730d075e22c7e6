//! `cargo xtask mem`: memory bounds against a budget (not built yet).

use crate::util::Failures;

pub fn run(_args: &[String]) -> Result<(), Failures> {
    eprintln!("xtask mem: the firmware example does not exist yet; nothing to measure");
    Ok(())
}
