//! The files layer of the jail: a Landlock ruleset that lets the process
//! read what a plugin needs and write only its scratch folder.

use std::path::{Path, PathBuf};

/// The running kernel's Landlock ABI version, or why it has none.
pub fn kernel_abi() -> Result<i32, String> {
    #[cfg(target_os = "linux")]
    {
        const LANDLOCK_CREATE_RULESET_VERSION: libc::c_uint = 1;
        // SAFETY: with a null attribute, size 0 and the VERSION flag the
        // call only returns the ABI version; it reads and writes no memory.
        let abi = unsafe {
            libc::syscall(
                libc::SYS_landlock_create_ruleset,
                std::ptr::null::<libc::c_void>(),
                0usize,
                LANDLOCK_CREATE_RULESET_VERSION,
            )
        };
        if abi > 0 {
            return Ok(abi as i32);
        }
        let e = std::io::Error::last_os_error();
        Err(match e.raw_os_error() {
            Some(libc::ENOSYS) => "this kernel has no Landlock (it needs Linux 5.13 or later, \
                                    built with CONFIG_SECURITY_LANDLOCK)"
                .to_owned(),
            Some(libc::EOPNOTSUPP) => {
                "Landlock is not enabled at boot (add it to the kernel's lsm= list)".to_owned()
            }
            _ => format!("Landlock is unavailable ({e})"),
        })
    }
    #[cfg(not(target_os = "linux"))]
    {
        Err("Landlock is Linux's; this system has no equivalent the tool uses".to_owned())
    }
}

/// What the dynamic loader and the Rust runtime read: the system's library
/// folders, the folders of every library this process has mapped (a Nix
/// store, a custom prefix), the loader's cache, this binary (for
/// backtraces) and the harmless devices.
pub fn system_paths() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = [
        "/lib",
        "/lib32",
        "/lib64",
        "/usr/lib",
        "/usr/lib32",
        "/usr/lib64",
        "/usr/local/lib",
        "/etc/ld.so.cache",
        "/etc/ld.so.conf",
        "/etc/ld.so.conf.d",
        "/dev/null",
        "/dev/zero",
        "/dev/urandom",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    if let Ok(maps) = std::fs::read_to_string("/proc/self/maps") {
        for line in maps.lines() {
            let Some(path) = line.split_whitespace().nth(5) else {
                continue;
            };
            if path.starts_with('/') && path.contains(".so") {
                if let Some(folder) = Path::new(path).parent() {
                    if !paths.iter().any(|p| p == folder) {
                        paths.push(folder.to_path_buf());
                    }
                }
            }
        }
    }
    if let Ok(exe) = std::env::current_exe() {
        paths.push(exe);
    }
    paths
}

/// Restricts this thread, and the threads it starts from now on, to
/// reading `read` (files, or folders and what is beneath them) and reading
/// and writing `scratch`. Signals to processes outside the jail are scoped
/// out too where the kernel can (Landlock ABI 6). Paths that do not exist
/// are skipped.
#[cfg(target_os = "linux")]
pub fn restrict(read: &[PathBuf], scratch: Option<&Path>) -> Result<(), String> {
    use landlock::{
        path_beneath_rules, Access, AccessFs, CompatLevel, Compatible, RulesetAttr,
        RulesetCreatedAttr, RulesetStatus, Scope, ABI,
    };
    let abi = ABI::V6;
    let read_access = AccessFs::from_read(abi);
    let mut ruleset = landlock::Ruleset::default()
        .set_compatibility(CompatLevel::BestEffort)
        .handle_access(AccessFs::from_all(abi))
        .map_err(|e| e.to_string())?
        .scope(Scope::Signal)
        .map_err(|e| e.to_string())?
        .create()
        .map_err(|e| e.to_string())?
        .add_rules(path_beneath_rules(read, read_access))
        .map_err(|e| e.to_string())?;
    if let Some(scratch) = scratch {
        ruleset = ruleset
            .add_rules(path_beneath_rules([scratch], AccessFs::from_all(abi)))
            .map_err(|e| e.to_string())?;
    }
    // Writing to /dev/null is how libraries discard output.
    ruleset = ruleset
        .add_rules(path_beneath_rules(["/dev/null"], AccessFs::WriteFile))
        .map_err(|e| e.to_string())?;
    let status = ruleset.restrict_self().map_err(|e| e.to_string())?;
    match status.ruleset {
        RulesetStatus::NotEnforced => Err("the kernel did not enforce the ruleset".to_owned()),
        RulesetStatus::FullyEnforced | RulesetStatus::PartiallyEnforced => Ok(()),
    }
}

/// Not Linux: nothing to apply ([`kernel_abi`] says why).
#[cfg(not(target_os = "linux"))]
pub fn restrict(_read: &[PathBuf], _scratch: Option<&Path>) -> Result<(), String> {
    Err("no Landlock on this system".to_owned())
}
