//! Criterion's medians of `cargo bench --bench scaling`, read from its
//! `estimates.json` files.

use std::path::{Path, PathBuf};

/// One curve benches/scaling.rs times.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct What {
    /// The criterion id's middle part: `scaling/<id>/<n>`.
    pub id: &'static str,
    /// The report's row label and legend entry (no combining accents: the
    /// figure's font draws them apart from their letter).
    pub label: &'static str,
    /// Timed only on redundant chains, n > m = 3 (the controller's steps).
    pub redundant_only: bool,
}

const fn what(id: &'static str, label: &'static str, redundant_only: bool) -> What {
    What {
        id,
        label,
        redundant_only,
    }
}

/// Every curve, in the report's order.
pub const WHAT: [What; 9] = [
    what("rnea", "RNEA τ", false),
    what("regressor", "regressor Y (n × 11n)", false),
    what("inertia", "M (CRBA)", false),
    what("jacobian", "J, tool position (3 × n)", false),
    what("jacobian_rate", "dJ/dt", false),
    what(
        "step_least_squares",
        "step, least squares (information form)",
        true,
    ),
    what(
        "step_covariance",
        "step, least squares (covariance form)",
        true,
    ),
    what(
        "step_square_root",
        "step, least squares (square-root form)",
        true,
    ),
    what("step_gradient", "step, gradient law", true),
];

/// The joint counts of the family (benches/common/dh_family.rs, `SIZES`).
pub const SIZES: [usize; 5] = [3, 5, 7, 10, 14];

/// The task dimension of the family's controller (the tool position).
const TASK_DIM: usize = 3;

impl What {
    /// The sizes this curve is timed at.
    pub fn sizes(&self) -> Vec<usize> {
        SIZES
            .into_iter()
            .filter(|&n| !self.redundant_only || n > TASK_DIM)
            .collect()
    }
}

/// The medians of one curve: `ns[j]` at `n[j]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// What was timed.
    pub what: What,
    /// The sizes, increasing.
    pub n: Vec<usize>,
    /// Median time per call (ns) at each size.
    pub ns: Vec<f64>,
}

/// `criterion/scaling/<id>/<n>/new/estimates.json`.
fn estimates(criterion: &Path, id: &str, n: usize) -> PathBuf {
    criterion
        .join("scaling")
        .join(id)
        .join(n.to_string())
        .join("new")
        .join("estimates.json")
}

/// The `median.point_estimate` (ns) of one estimates.json.
fn median(path: &Path, text: &str) -> Result<f64, String> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("{}: {e}", path.display()))?;
    value["median"]["point_estimate"]
        .as_f64()
        .ok_or_else(|| format!("{}: no median.point_estimate", path.display()))
}

/// Every curve of `WHAT` at each of its sizes, from criterion's output
/// folder `criterion` (target/criterion).
///
/// # Errors
/// The benchmarks whose results are missing, all named, or a file that is
/// not criterion's estimates.
pub fn read(criterion: &Path) -> Result<Vec<Curve>, String> {
    let mut missing = Vec::new();
    let mut curves = Vec::new();
    let mut expected = 0;
    for what in WHAT {
        let n = what.sizes();
        let mut ns = Vec::new();
        for &n in &n {
            let path = estimates(criterion, what.id, n);
            match std::fs::read_to_string(&path) {
                Ok(text) => ns.push(median(&path, &text)?),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    missing.push(format!("scaling/{}/{n}", what.id));
                }
                Err(e) => return Err(format!("{}: {e}", path.display())),
            }
        }
        expected += n.len();
        curves.push(Curve { what, n, ns });
    }
    let run = "run `cargo bench --bench scaling` first";
    match missing.len() {
        0 => Ok(curves),
        all if all == expected => Err(format!(
            "no criterion results in {} ({run})",
            criterion.join("scaling").display()
        )),
        _ => Err(format!(
            "missing criterion results in {}: {} ({run})",
            criterion.display(),
            missing.join(", ")
        )),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Writes a criterion tree with median `ns(id, n)` for every benchmark
    /// but those `skip` names.
    pub fn write_tree(dir: &Path, ns: impl Fn(&str, usize) -> f64, skip: &[(&str, usize)]) {
        for what in WHAT {
            let id = what.id;
            for n in what
                .sizes()
                .into_iter()
                .filter(|n| !skip.contains(&(id, *n)))
            {
                let path = estimates(dir, id, n);
                std::fs::create_dir_all(path.parent().unwrap()).unwrap();
                let json = format!(
                    r#"{{"mean":{{"point_estimate":1.0}},"median":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":0.0,"upper_bound":2.0}},"point_estimate":{},"standard_error":0.1}}}}"#,
                    ns(id, n)
                );
                std::fs::write(path, json).unwrap();
            }
        }
    }

    /// A fresh folder under the system's temporary one.
    pub fn temp(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("xtask-scaling-{name}-{}", std::process::id()))
    }

    #[test]
    fn reads_every_median() {
        let dir = temp("read");
        write_tree(&dir, |id, n| (id.len() * n) as f64 + 0.5, &[]);
        let curves = read(&dir).unwrap();
        assert_eq!(curves.len(), WHAT.len());
        for c in &curves {
            let id = c.what.id;
            let sizes: &[usize] = if id.starts_with("step") {
                &SIZES[1..]
            } else {
                &SIZES
            };
            assert_eq!(c.n, sizes, "{id}");
            let expected: Vec<f64> = sizes.iter().map(|n| (id.len() * n) as f64 + 0.5).collect();
            assert_eq!(c.ns, expected, "{id}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn names_what_is_missing() {
        let dir = temp("missing");
        let e = read(&dir).unwrap_err();
        assert!(
            e.contains("no criterion results") && e.contains("cargo bench --bench scaling"),
            "{e}"
        );
        write_tree(&dir, |_, _| 1.0, &[("rnea", 14), ("step_gradient", 5)]);
        let e = read(&dir).unwrap_err();
        assert!(
            e.contains(": scaling/rnea/14, scaling/step_gradient/5 ("),
            "{e}"
        );
        write_tree(&dir, |_, _| 1.0, &[]);
        let path = estimates(&dir, "inertia", 7);
        std::fs::write(&path, r#"{"mean":{"point_estimate":1.0}}"#).unwrap();
        let e = read(&dir).unwrap_err();
        assert!(
            e.contains("inertia/7/new/estimates.json: no median.point_estimate"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_names_and_sizes_are_those_of_the_benchmarks() {
        let bench = include_str!("../../../benches/scaling.rs");
        for what in WHAT {
            let id = what.id;
            assert!(
                bench.contains(&format!("\"{id}\"")),
                "benches/scaling.rs lacks {id}"
            );
        }
        assert!(bench.contains("if n <= task.task_dim() {"));
        let family = include_str!("../../../benches/common/dh_family.rs");
        assert!(family.contains(&format!("pub const SIZES: [usize; 5] = {SIZES:?};")));
    }
}
