//! Project tasks. `cargo xtask reproduce` reproduces the simulation of
//! Tatlicioglu et al. (2009), section 7; `cargo xtask reproduce --help` says how.
//! `cargo xtask demo` runs the 7-joint Panda end to end (`cargo xtask demo --help`).

mod claims;
mod demo;
mod demo_options;
mod demo_report;
mod figures;
mod options;
mod plots;
mod report;
mod runs;

use options::{Estimate, Only, Options};
use selfmotion::sim::InitialEstimate;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("reproduce") => match options::parse(&args[1..]) {
            Ok(Some(o)) => match reproduce(&o) {
                Ok(true) => ExitCode::SUCCESS,
                Ok(false) => ExitCode::FAILURE,
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            },
            Ok(None) => {
                println!("{}", options::HELP);
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Some("demo") => match demo_options::parse(&args[1..]) {
            Ok(Some(o)) => match demo::demo(&o) {
                Ok(true) => ExitCode::SUCCESS,
                Ok(false) => ExitCode::FAILURE,
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            },
            Ok(None) => {
                println!("{}", demo_options::HELP);
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Some("-h" | "--help") | None => {
            println!(
                "cargo xtask <task>\n\ntasks:\n  reproduce   the paper's simulation (see `cargo xtask reproduce --help`)\n  demo        the 7-joint Panda end to end (see `cargo xtask demo --help`)"
            );
            ExitCode::SUCCESS
        }
        Some(other) => {
            eprintln!("error: unknown task {other}; try `cargo xtask --help`");
            ExitCode::FAILURE
        }
    }
}

/// The comparison estimate run beside the protocol's: the largest
/// underestimate (in steps of 0.1 φ) from which both runs complete.
const COMPARISON_FRACTION: f64 = 0.9;

fn describe(e: &Estimate) -> (String, InitialEstimate) {
    match e {
        Estimate::Fraction(f) if *f == 0.5 => ("φ̂(t0) = ½φ".into(), InitialEstimate::Fraction(0.5)),
        Estimate::Fraction(f) if *f == 1.0 => ("φ̂(t0) = φ".into(), InitialEstimate::Fraction(1.0)),
        Estimate::Fraction(f) => (format!("φ̂(t0) = {f}φ"), InitialEstimate::Fraction(*f)),
        Estimate::Values(v) => (format!("φ̂(t0) = {v:?}"), InitialEstimate::Values(v.clone())),
    }
}

fn reproduce(o: &Options) -> Result<bool, String> {
    let start = std::time::Instant::now();
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    let t1 = if o.only == Only::Paper {
        runs::PAPER_END
    } else {
        runs::EXTENDED_END
    };
    let (label, estimate) = describe(&o.estimate);
    let mut configurations = vec![("protocol".to_string(), label, estimate)];
    if o.estimate != Estimate::Fraction(COMPARISON_FRACTION) {
        let (label, estimate) = describe(&Estimate::Fraction(COMPARISON_FRACTION));
        configurations.push(("comparison".into(), label, estimate));
    }
    let mut pairs = Vec::new();
    for (stem, label, estimate) in &configurations {
        let with = runs::run(
            &format!("{stem}_ks2"),
            label,
            estimate.clone(),
            2.0,
            t1,
            o.rtol,
        )?;
        let without = runs::run(
            &format!("{stem}_ks0"),
            label,
            estimate.clone(),
            0.0,
            t1,
            o.rtol,
        )?;
        for r in [&with, &without] {
            let path = o.out.join(format!("{}.csv", r.name));
            let file =
                std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            r.table()
                .write_csv(std::io::BufWriter::new(file))
                .map_err(|e| format!("{}: {e}", path.display()))?;
            println!("wrote {}", path.display());
        }
        pairs.push((stem.clone(), with, without));
    }
    let ok = report::write(o, &pairs, t1)?;
    println!("wrote {}", o.out.join("report.md").display());
    if let Some(docs) = &o.docs {
        copy_docs(&o.out, docs)?;
        println!("refreshed the figures and report in {}", docs.display());
    }
    println!("done in {:.2} s", start.elapsed().as_secs_f64());
    if !ok {
        eprintln!("a closed-loop identity exceeded its tolerance: see report.md");
    }
    let mut failed = false;
    for (_, with, without) in &pairs {
        for r in [with, without] {
            if runs::failed(r) {
                eprintln!("run {} failed: {}", r.name, runs::stop_reason(r));
                failed = true;
            }
        }
    }
    Ok(ok && !failed)
}

/// Copies the PNG figures and report.md from `out` to `docs`.
pub(crate) fn copy_docs(out: &std::path::Path, docs: &std::path::Path) -> Result<(), String> {
    std::fs::create_dir_all(docs).map_err(|e| format!("{}: {e}", docs.display()))?;
    let entries = std::fs::read_dir(out).map_err(|e| format!("{}: {e}", out.display()))?;
    for entry in entries {
        let path = entry.map_err(|e| e.to_string())?.path();
        let keep = path.extension().is_some_and(|x| x == "png")
            || path.file_name().is_some_and(|n| n == "report.md");
        if keep {
            let target = docs.join(path.file_name().unwrap_or_default());
            std::fs::copy(&path, &target).map_err(|e| format!("{}: {e}", target.display()))?;
        }
    }
    Ok(())
}
