//! The calls layer of the jail: seccomp-bpf filters over the system calls
//! that reach past the process (sockets, programs, processes, other
//! processes' memory and signals), and the `SIGSYS` handler that tells
//! `cet` which one was tried.
//!
//! The filters deny by name and allow the rest: the files are Landlock's
//! (an allow-list), and a deny-list of what reaches out keeps every library
//! a plugin may link working. What is denied, and how:
//!
//! | calls | action | why |
//! |---|---|---|
//! | `socket`, `socketpair` | refused, `EACCES`, recorded | no network and no local sockets (ssh-agent, X11, D-Bus); library code (a user lookup) tries one innocently and copes with the error |
//! | `execve`, `execveat`, `fork`, `vfork`, `clone` without `CLONE_THREAD` | the process is stopped (`SIGSYS`), recorded | no species needs a program or a process; a plugin that tries is stopped where it tried, and named |
//! | `ptrace`, `process_vm_readv`/`writev` | stopped, recorded | another process' memory |
//! | `kill`, `tgkill`, `rt_sigqueueinfo`, `rt_tgsigqueueinfo` to another process, `tkill`, `pidfd_send_signal` | stopped, recorded | signals to other processes (Landlock ABI 6 scopes them out too) |
//! | `clone3` | `ENOSYS` | its flags are behind a pointer a filter cannot read; the C library then starts threads with `clone`, which is checked |
//! | `io_uring_*` | `EPERM` | its operations would bypass these filters |
//! | `unshare`, `setns`, `mount`, `chroot`, `bpf`, `perf_event_open`, `keyctl`, `userfaultfd`, terminal injection (`TIOCSTI`) | `EPERM` | ways out of, or under, the jail |
//! | installing a `SIGSYS` handler | `EPERM` | the handler that records the call is the host's |

#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
use std::sync::OnceLock;

#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
use crate::progress::Progress;

/// The argument of the `exit_group` through which the `SIGSYS` handler has
/// the kernel stop the process with `SIGSYS` (a filter kills on it): the
/// handler may not reinstall the default action, since installing `SIGSYS`
/// handlers is denied.
const STOP_WITH_SIGSYS: u64 = 0x5EC0_0D1E;

/// Whether seccomp filters can be installed here, or why not.
pub fn available() -> Result<(), String> {
    #[cfg(all(
        target_os = "linux",
        any(target_arch = "x86_64", target_arch = "aarch64")
    ))]
    {
        // SAFETY: PR_GET_SECCOMP reads the calling thread's mode; no memory.
        let mode = unsafe { libc::prctl(libc::PR_GET_SECCOMP, 0, 0, 0, 0) };
        if mode < 0 {
            return Err(format!(
                "this kernel has no seccomp ({})",
                std::io::Error::last_os_error()
            ));
        }
        Ok(())
    }
    #[cfg(not(all(
        target_os = "linux",
        any(target_arch = "x86_64", target_arch = "aarch64")
    )))]
    {
        Err("seccomp filters are built for Linux on x86_64 and aarch64 only".to_owned())
    }
}

/// A call's name and, in words, what it does: ("execve", "run a program").
pub fn describe(call: i64) -> (&'static str, &'static str) {
    #[cfg(all(
        target_os = "linux",
        any(target_arch = "x86_64", target_arch = "aarch64")
    ))]
    {
        use libc::*;
        let call = normalise(call);
        let table: &[(i64, &str, &str)] = &[
            (
                SYS_socket,
                "socket",
                "open a socket (the network, or a local one such as ssh-agent's)",
            ),
            (SYS_socketpair, "socketpair", "open a pair of sockets"),
            (SYS_execve, "execve", "run a program"),
            (SYS_execveat, "execveat", "run a program"),
            (SYS_clone, "clone", "start a process"),
            #[cfg(target_arch = "x86_64")]
            (SYS_fork, "fork", "start a process"),
            #[cfg(target_arch = "x86_64")]
            (SYS_vfork, "vfork", "start a process"),
            (SYS_ptrace, "ptrace", "trace another process"),
            (
                SYS_process_vm_readv,
                "process_vm_readv",
                "read another process' memory",
            ),
            (
                SYS_process_vm_writev,
                "process_vm_writev",
                "write another process' memory",
            ),
            (SYS_kill, "kill", "send a signal to another process"),
            (SYS_tgkill, "tgkill", "send a signal to another process"),
            (SYS_tkill, "tkill", "send a signal to another thread"),
            (
                SYS_rt_sigqueueinfo,
                "rt_sigqueueinfo",
                "send a signal to another process",
            ),
            (
                SYS_rt_tgsigqueueinfo,
                "rt_tgsigqueueinfo",
                "send a signal to another process",
            ),
            (
                SYS_pidfd_send_signal,
                "pidfd_send_signal",
                "send a signal to another process",
            ),
        ];
        table
            .iter()
            .find(|(nr, _, _)| *nr == call)
            .map(|(_, name, what)| (*name, *what))
            .unwrap_or(("an unknown call", "make a system call the jail denies"))
    }
    #[cfg(not(all(
        target_os = "linux",
        any(target_arch = "x86_64", target_arch = "aarch64")
    )))]
    {
        let _ = call;
        ("an unknown call", "make a system call the jail denies")
    }
}

#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
const X32_BIT: i64 = 0x4000_0000;

/// An x32 call's x86_64 number (the kernel here may serve x32 programs,
/// whose calls carry a bit and, for some, numbers of their own).
#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
fn normalise(call: i64) -> i64 {
    #[cfg(target_arch = "x86_64")]
    {
        match call & !X32_BIT {
            520 => libc::SYS_execve,
            545 => libc::SYS_execveat,
            521 => libc::SYS_ptrace,
            539 => libc::SYS_process_vm_readv,
            540 => libc::SYS_process_vm_writev,
            524 => libc::SYS_rt_sigqueueinfo,
            536 => libc::SYS_rt_tgsigqueueinfo,
            other => other,
        }
    }
    #[cfg(target_arch = "aarch64")]
    {
        call
    }
}

/// Whether a trapped call is refused (the plugin sees `EACCES` and goes
/// on) rather than stopping the process.
#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
fn refused(call: i64) -> bool {
    let call = normalise(call);
    call == libc::SYS_socket || call == libc::SYS_socketpair
}

#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
static REPORT: OnceLock<&'static Progress> = OnceLock::new();

/// Where the `SIGSYS` handler records the calls it catches: the host's
/// progress file, which `cet` reads. Set once, before [`install`].
#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
pub fn report_to(progress: &'static Progress) {
    let _ = REPORT.set(progress);
}

#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
static ECHO: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Installs the handler and the filters, for this thread and those it
/// starts from now on (call it while the process has one thread). With
/// `echo`, the handler also writes each call it catches to standard error
/// (see [`super::parse_echo`]).
#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
pub fn install(echo: bool) -> Result<(), String> {
    ECHO.store(echo, std::sync::atomic::Ordering::Relaxed);
    use seccompiler::{
        BpfProgram, SeccompAction, SeccompCmpArgLen as Len, SeccompCmpOp as Op,
        SeccompCondition as Cond, SeccompFilter, SeccompRule, TargetArch,
    };
    use std::collections::BTreeMap;

    // The handler first: a trap with no handler would kill the process
    // without a word.
    // SAFETY: a zeroed sigaction with our handler and SA_SIGINFO; the
    // handler only does async-signal-safe things (atomic stores, registers,
    // one system call).
    unsafe {
        let mut action: libc::sigaction = std::mem::zeroed();
        action.sa_sigaction = on_sigsys as *const () as usize;
        action.sa_flags = libc::SA_SIGINFO;
        libc::sigemptyset(&mut action.sa_mask);
        if libc::sigaction(libc::SIGSYS, &action, std::ptr::null_mut()) != 0 {
            return Err(format!(
                "cannot install the SIGSYS handler: {}",
                std::io::Error::last_os_error()
            ));
        }
    }
    let arch: TargetArch = std::env::consts::ARCH
        .try_into()
        .map_err(|e| format!("{e:?}"))?;
    let e = |e: seccompiler::BackendError| e.to_string();
    // SAFETY: getpid has no preconditions.
    let me = u64::from(unsafe { libc::getpid() } as u32);
    let not_me = |arg| -> Result<Vec<SeccompRule>, String> {
        Ok(vec![SeccompRule::new(vec![Cond::new(
            arg,
            Len::Dword,
            Op::Ne,
            me,
        )
        .map_err(e)?])
        .map_err(e)?])
    };
    let always = Vec::new;

    let mut trap: BTreeMap<i64, Vec<SeccompRule>> = BTreeMap::new();
    for nr in [
        libc::SYS_socket,
        libc::SYS_socketpair,
        libc::SYS_execve,
        libc::SYS_execveat,
        libc::SYS_ptrace,
        libc::SYS_process_vm_readv,
        libc::SYS_process_vm_writev,
        libc::SYS_tkill,
        libc::SYS_pidfd_send_signal,
        #[cfg(target_arch = "x86_64")]
        libc::SYS_fork,
        #[cfg(target_arch = "x86_64")]
        libc::SYS_vfork,
    ] {
        trap.insert(nr, always());
    }
    trap.insert(
        libc::SYS_clone,
        vec![SeccompRule::new(vec![Cond::new(
            0,
            Len::Qword,
            Op::MaskedEq(libc::CLONE_THREAD as u64),
            0,
        )
        .map_err(e)?])
        .map_err(e)?],
    );
    for nr in [
        libc::SYS_kill,
        libc::SYS_tgkill,
        libc::SYS_rt_sigqueueinfo,
        libc::SYS_rt_tgsigqueueinfo,
    ] {
        trap.insert(nr, not_me(0)?);
    }

    let mut deny: BTreeMap<i64, Vec<SeccompRule>> = BTreeMap::new();
    for nr in [
        libc::SYS_io_uring_setup,
        libc::SYS_io_uring_enter,
        libc::SYS_io_uring_register,
        libc::SYS_unshare,
        libc::SYS_setns,
        libc::SYS_mount,
        libc::SYS_umount2,
        libc::SYS_pivot_root,
        libc::SYS_chroot,
        libc::SYS_bpf,
        libc::SYS_perf_event_open,
        libc::SYS_keyctl,
        libc::SYS_add_key,
        libc::SYS_request_key,
        libc::SYS_userfaultfd,
        libc::SYS_open_tree,
        libc::SYS_move_mount,
        libc::SYS_fsopen,
    ] {
        deny.insert(nr, always());
    }
    // The request's type differs between C libraries.
    #[allow(clippy::unnecessary_cast)]
    deny.insert(
        libc::SYS_ioctl,
        vec![
            SeccompRule::new(vec![
                Cond::new(1, Len::Dword, Op::Eq, libc::TIOCSTI as u64).map_err(e)?
            ])
            .map_err(e)?,
            SeccompRule::new(vec![Cond::new(
                1,
                Len::Dword,
                Op::Eq,
                libc::TIOCLINUX as u64,
            )
            .map_err(e)?])
            .map_err(e)?,
        ],
    );
    deny.insert(
        libc::SYS_rt_sigaction,
        vec![SeccompRule::new(vec![
            Cond::new(0, Len::Dword, Op::Eq, libc::SIGSYS as u64).map_err(e)?,
            Cond::new(1, Len::Qword, Op::Ne, 0).map_err(e)?,
        ])
        .map_err(e)?],
    );

    let mut no_such: BTreeMap<i64, Vec<SeccompRule>> = BTreeMap::new();
    no_such.insert(libc::SYS_clone3, always());

    let mut kill: BTreeMap<i64, Vec<SeccompRule>> = BTreeMap::new();
    kill.insert(
        libc::SYS_exit_group,
        vec![SeccompRule::new(vec![
            Cond::new(0, Len::Qword, Op::Eq, STOP_WITH_SIGSYS).map_err(e)?
        ])
        .map_err(e)?],
    );

    #[cfg(target_arch = "x86_64")]
    for map in [&mut trap, &mut deny, &mut no_such] {
        add_x32_aliases(map);
    }

    let filters = [
        (trap, SeccompAction::Trap),
        (deny, SeccompAction::Errno(libc::EPERM as u32)),
        (no_such, SeccompAction::Errno(libc::ENOSYS as u32)),
        (kill, SeccompAction::KillProcess),
    ];
    for (rules, action) in filters {
        let program: BpfProgram = SeccompFilter::new(rules, SeccompAction::Allow, action, arch)
            .map_err(e)?
            .try_into()
            .map_err(e)?;
        seccompiler::apply_filter(&program).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The same rules under the x32 numbers of each call.
#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
fn add_x32_aliases(map: &mut std::collections::BTreeMap<i64, Vec<seccompiler::SeccompRule>>) {
    let own: &[(i64, i64)] = &[
        (libc::SYS_execve, 520),
        (libc::SYS_execveat, 545),
        (libc::SYS_ptrace, 521),
        (libc::SYS_process_vm_readv, 539),
        (libc::SYS_process_vm_writev, 540),
        (libc::SYS_rt_sigqueueinfo, 524),
        (libc::SYS_rt_tgsigqueueinfo, 536),
        (libc::SYS_ioctl, 514),
        (libc::SYS_rt_sigaction, 512),
    ];
    let entries: Vec<(i64, Vec<seccompiler::SeccompRule>)> =
        map.iter().map(|(k, v)| (*k, v.clone())).collect();
    for (nr, rules) in entries {
        let x32 = own.iter().find(|(n, _)| *n == nr).map_or(nr, |(_, x)| *x);
        map.insert(x32 | X32_BIT, rules);
    }
}

/// Not available here ([`available`] says why).
#[cfg(not(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
)))]
pub fn install(_echo: bool) -> Result<(), String> {
    available()
}

/// Writes `cet-jail: <how> <call>` to standard error, without allocating
/// (it runs in the signal handler).
#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
fn echo(how: &[u8], call: i64) {
    let mut line = [0u8; 64];
    let mut n = 0;
    for &b in super::ECHO_PREFIX.as_bytes().iter().chain(how).chain(b" ") {
        line[n] = b;
        n += 1;
    }
    let mut digits = [0u8; 20];
    let mut d = 0;
    let mut v = call.unsigned_abs();
    loop {
        digits[d] = b'0' + (v % 10) as u8;
        d += 1;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    while d > 0 {
        d -= 1;
        line[n] = digits[d];
        n += 1;
    }
    line[n] = b'\n';
    n += 1;
    // SAFETY: write(2) from a handler is async-signal-safe; the buffer is
    // ours and n bytes long.
    unsafe {
        libc::write(2, line.as_ptr().cast(), n);
    }
}

/// The `SIGSYS` handler: a trapped call is recorded in the progress file,
/// then refused (the call returns `-EACCES`) or the process is stopped with
/// `SIGSYS`.
#[cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]
extern "C" fn on_sigsys(
    _signal: libc::c_int,
    info: *mut libc::siginfo_t,
    context: *mut libc::c_void,
) {
    // SAFETY: the kernel passes a valid siginfo for a SA_SIGINFO handler;
    // for SIGSYS its union holds (call address, call number, arch), the
    // number at byte 24 on 64-bit Linux.
    let call = i64::from(unsafe { *(info as *const u8).add(24).cast::<libc::c_int>() });
    let report = REPORT.get();
    let echoing = ECHO.load(std::sync::atomic::Ordering::Relaxed);
    if refused(call) && !context.is_null() {
        if let Some(p) = report {
            p.record_refused(call);
        }
        if echoing {
            echo(b"refused", call);
        }
        // SAFETY: the context is the interrupted thread's, valid for the
        // handler; setting the return register is how the call "returns".
        unsafe {
            let context = &mut *(context as *mut libc::ucontext_t);
            let result = -(libc::EACCES as i64);
            #[cfg(target_arch = "x86_64")]
            {
                context.uc_mcontext.gregs[libc::REG_RAX as usize] = result;
            }
            #[cfg(target_arch = "aarch64")]
            {
                context.uc_mcontext.regs[0] = result as u64;
            }
        }
        return;
    }
    if let Some(p) = report {
        p.record_stopped(call);
    }
    if echoing {
        echo(b"stopped", call);
    }
    // SAFETY: exit_group with the agreed argument, which a filter turns
    // into the kernel killing the process with SIGSYS.
    unsafe {
        libc::syscall(libc::SYS_exit_group, STOP_WITH_SIGSYS);
        libc::_exit(159);
    }
}
