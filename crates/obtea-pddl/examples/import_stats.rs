//! Imports a PDDL domain + problem and prints what the scenario holds, how long the import took
//! and the process's peak resident memory: `import_stats DOMAIN PROBLEM`. For measuring the
//! importer (docs/performance.md); Linux only for the memory figure (`VmHWM` of /proc/self/status).

use std::time::Instant;

fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, domain, problem] = args.as_slice() else {
        eprintln!("usage: import_stats DOMAIN PROBLEM");
        std::process::exit(2);
    };
    let t0 = Instant::now();
    match obtea_pddl::from_files(domain.as_ref(), problem.as_ref()) {
        Ok(imp) => println!(
            "atoms {} ground_actions {} reached {} import_s {:.3} peak_rss_mib {:.1}",
            imp.scenario.n_atoms(),
            imp.scenario.actions.len(),
            imp.stats.reached_atoms,
            t0.elapsed().as_secs_f64(),
            peak_rss_kib().unwrap_or(0) as f64 / 1024.0
        ),
        Err(e) => println!(
            "error after {:.3} s, peak_rss_mib {:.1}: {e}",
            t0.elapsed().as_secs_f64(),
            peak_rss_kib().unwrap_or(0) as f64 / 1024.0
        ),
    }
}
