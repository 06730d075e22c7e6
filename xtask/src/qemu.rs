//! `cargo xtask qemu`: the firmware under QEMU decides exactly as the host.

use crate::util::{Failures, ensure_program};

pub fn run(_args: &[String]) -> Result<(), Failures> {
    if let Err(e) = ensure_program("qemu-system-arm", "qemu-system-arm") {
        return Err(vec![e]);
    }
    eprintln!("xtask qemu: the firmware example does not exist yet; nothing to run");
    Ok(())
}
