//! Running the binary with its CPU time measured: the bounds the CLI and fuzz tests put
//! on a run ("refused before the work", "no run may hang") are bounds on the work the
//! child did, which a loaded machine does not inflate the way it inflates wall time
//! (at load 10 on 2 cores a 2 s refusal took over 10 s of wall time).
//!
//! The child's CPU time (user + system, all its threads) is read from
//! `/proc/<pid>/stat` while it runs, the last reading just before it is reaped; where
//! `/proc` is absent (not Linux) the wall time stands in for it.

#![allow(dead_code)] // each test binary uses part of it

use std::io::Read;
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::time::{Duration, Instant};

/// A finished (or killed) run of the binary.
pub struct Measured {
    /// Exit status and everything it wrote.
    pub output: Output,
    /// CPU seconds the child used (wall seconds where `/proc` is absent).
    pub cpu_seconds: f64,
    /// Wall seconds from spawn to exit.
    pub wall_seconds: f64,
    /// Whether it was killed at a bound.
    pub killed: bool,
}

/// Limits past which a run is killed.
#[derive(Clone, Copy)]
pub struct Bounds {
    /// CPU seconds (user + system).
    pub cpu: f64,
    /// Wall time: a backstop for a child that sleeps or blocks instead of working.
    pub wall: Duration,
}

impl Bounds {
    /// No bound at all (a run that must finish).
    pub const NONE: Bounds = Bounds {
        cpu: f64::INFINITY,
        wall: Duration::MAX,
    };
}

/// `utime + stime` of a live (or not yet reaped) process, in seconds; `None` without
/// `/proc`. Fields 14 and 15 of `/proc/<pid>/stat`, counted after the parenthesised
/// command name (which may itself hold spaces), in clock ticks of 1/100 s (`USER_HZ`
/// is 100 on every Linux ABI).
pub fn cpu_seconds(pid: u32) -> Option<f64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let after_name = &stat[stat.rfind(')')? + 1..];
    let fields: Vec<&str> = after_name.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i)?.parse::<u64>().ok();
    // after_name starts at field 3 (state): utime is field 14, stime field 15.
    Some((ticks(11)? + ticks(12)?) as f64 / 100.0)
}

/// Runs `command` with stdout and stderr captured (read on threads of their own, so
/// a child that writes much never blocks on a full pipe), polling it every 2 ms and
/// killing it past `bounds`.
pub fn run_measured(mut command: Command, bounds: Bounds) -> Measured {
    let start = Instant::now();
    let mut child = command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn the binary");
    let drain = |child: &mut Child, out: bool| {
        let mut pipe: Box<dyn Read + Send> = if out {
            Box::new(child.stdout.take().unwrap())
        } else {
            Box::new(child.stderr.take().unwrap())
        };
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            let _ = pipe.read_to_end(&mut bytes);
            bytes
        })
    };
    let stdout = drain(&mut child, true);
    let stderr = drain(&mut child, false);
    let pid = child.id();
    let mut cpu = 0.0;
    let mut killed = false;
    let status: ExitStatus = loop {
        // Read before reaping: a zombie still has its times, a reaped child has none.
        let wall = start.elapsed();
        let reading = cpu_seconds(pid);
        cpu = reading.unwrap_or(cpu);
        if let Some(status) = child.try_wait().expect("wait for the binary") {
            break status;
        }
        let used = if reading.is_some() { cpu } else { wall.as_secs_f64() };
        if used > bounds.cpu || wall > bounds.wall {
            killed = true;
            let _ = child.kill();
            break child.wait().expect("wait for the killed binary");
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let wall_seconds = start.elapsed().as_secs_f64();
    let cpu_seconds = if std::path::Path::new("/proc/self/stat").exists() {
        cpu
    } else {
        wall_seconds
    };
    Measured {
        output: Output {
            status,
            stdout: stdout.join().unwrap_or_default(),
            stderr: stderr.join().unwrap_or_default(),
        },
        cpu_seconds,
        wall_seconds,
        killed,
    }
}
