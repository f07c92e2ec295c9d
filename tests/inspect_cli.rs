//! `selfmotion inspect`, run as a process: its JSON against the library's own
//! calls (bit for bit) and against the identities `Y φ = τ = M θ̈ + N` and
//! `Y = Y_M + Y_N`; several states in one file; `--urdf` against the embedded
//! Panda; and every kind of bad input (exit 2, one line on stderr naming it).
#![allow(non_snake_case)]

use faer::{Col, ColMut, ColRef, Mat, MatMut};
use proptest::prelude::*;
use selfmotion::kinematics::{ChainTaskMap, PlanarTask, PlanarTaskMap, TaskMap};
use selfmotion::model::chain::SerialChain;
use selfmotion::model::{ChainDynamics, Dynamics, Friction, PaperArm};
use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_selfmotion");
const PANDA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/panda.urdf");

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("run selfmotion")
}

/// The JSON of a successful run (exit 0, nothing on stderr).
fn inspect(args: &[&str]) -> Value {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?} failed: {stderr}");
    assert!(stderr.is_empty(), "{args:?} wrote to stderr: {stderr}");
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// A comma list of `v`, each entry in a form that reads back exactly.
fn list(v: &[f64]) -> String {
    v.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

/// A file under cargo's per-test temporary folder holding `text`.
fn temp_file(name: &str, text: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, text).expect("write temp file");
    path
}

fn numbers(v: &Value, what: &str) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("{what} is not an array"))
        .iter()
        .map(|x| {
            x.as_f64()
                .unwrap_or_else(|| panic!("{what}: {x} is not a number"))
        })
        .collect()
}

fn json_col(report: &Value, key: &str) -> Col<f64> {
    let v = numbers(&report[key], key);
    Col::from_fn(v.len(), |i| v[i])
}

fn json_mat(report: &Value, key: &str) -> Mat<f64> {
    let rows: Vec<Vec<f64>> = report[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is not an array"))
        .iter()
        .map(|row| numbers(row, key))
        .collect();
    let cols = rows.first().map_or(0, Vec::len);
    assert!(rows.iter().all(|r| r.len() == cols), "{key} is ragged");
    Mat::from_fn(rows.len(), cols, |i, j| rows[i][j])
}

/// The library's values at one state, in the binary's key names.
struct Expected {
    cols: Vec<(&'static str, Col<f64>)>,
    mats: Vec<(&'static str, Mat<f64>)>,
}

/// `M`, `N`, `Y_M`, `Y_N`, `x`, `J`, `J̇` by the traits; `Y` and `τ` by
/// `full` (the model's own full regressor and inverse dynamics).
fn expected<D: Dynamics, T: TaskMap>(
    dynamics: &D,
    task: &T,
    phi: ColRef<'_, f64>,
    [theta, dtheta, ddtheta]: [ColRef<'_, f64>; 3],
    full: impl FnOnce(&mut D::Workspace, MatMut<'_, f64>, ColMut<'_, f64>),
) -> Expected {
    let (n, p, m) = (dynamics.dof(), dynamics.num_parameters(), task.task_dim());
    let mut ws = dynamics.workspace();
    let (mut M, mut N) = (Mat::zeros(n, n), Col::zeros(n));
    let (mut Y, mut Y_M, mut Y_N) = (Mat::zeros(n, p), Mat::zeros(n, p), Mat::zeros(n, p));
    let mut tau = Col::zeros(n);
    dynamics.inertia(&mut ws, theta, phi, M.as_mut()).unwrap();
    dynamics
        .nonlinear(&mut ws, theta, dtheta, phi, N.as_mut())
        .unwrap();
    dynamics
        .inertia_regressor(&mut ws, theta, ddtheta, Y_M.as_mut())
        .unwrap();
    dynamics
        .nonlinear_regressor(&mut ws, theta, dtheta, Y_N.as_mut())
        .unwrap();
    full(&mut ws, Y.as_mut(), tau.as_mut());
    let mut tws = task.workspace();
    let (mut x, mut J, mut Jdot) = (Col::zeros(m), Mat::zeros(m, n), Mat::zeros(m, n));
    task.position(&mut tws, theta, x.as_mut()).unwrap();
    task.jacobian(&mut tws, theta, J.as_mut()).unwrap();
    task.jacobian_rate(&mut tws, theta, dtheta, Jdot.as_mut())
        .unwrap();
    Expected {
        cols: vec![("phi", phi.to_owned()), ("N", N), ("tau", tau), ("x", x)],
        mats: vec![
            ("M", M),
            ("Y", Y),
            ("Y_M", Y_M),
            ("Y_N", Y_N),
            ("J", J),
            ("Jdot", Jdot),
        ],
    }
}

/// Every value of `report` equals the library's, bit for bit.
fn assert_equal(report: &Value, expected: &Expected) {
    for (key, want) in &expected.cols {
        assert_eq!(json_col(report, key), *want, "{key}");
    }
    for (key, want) in &expected.mats {
        assert_eq!(json_mat(report, key), *want, "{key}");
    }
}

/// `Y φ = τ = M θ̈ + N` and `Y = Y_M + Y_N` on the report alone, to rounding
/// (relative to the sizes of the terms summed).
fn assert_identities(report: &Value) {
    let (phi, tau, N) = (
        json_col(report, "phi"),
        json_col(report, "tau"),
        json_col(report, "N"),
    );
    let ddtheta = json_col(report, "ddtheta");
    let (M, Y) = (json_mat(report, "M"), json_mat(report, "Y"));
    let (Y_M, Y_N) = (json_mat(report, "Y_M"), json_mat(report, "Y_N"));
    let close = |a: f64, b: f64, scale: f64, what: &str| {
        assert!((a - b).abs() <= 1e-12 * (1.0 + scale), "{what}: {a} vs {b}");
    };
    for i in 0..tau.nrows() {
        let y_phi: f64 = (0..phi.nrows()).map(|j| Y[(i, j)] * phi[j]).sum();
        let y_scale: f64 = (0..phi.nrows()).map(|j| (Y[(i, j)] * phi[j]).abs()).sum();
        close(y_phi, tau[i], y_scale, "Y φ = τ");
        let m_dd: f64 = (0..ddtheta.nrows()).map(|j| M[(i, j)] * ddtheta[j]).sum();
        let m_scale: f64 = (0..ddtheta.nrows())
            .map(|j| (M[(i, j)] * ddtheta[j]).abs())
            .sum();
        close(m_dd + N[i], tau[i], m_scale + N[i].abs(), "M θ̈ + N = τ");
        for j in 0..phi.nrows() {
            let scale = Y_M[(i, j)].abs() + Y_N[(i, j)].abs();
            close(Y_M[(i, j)] + Y_N[(i, j)], Y[(i, j)], scale, "Y = Y_M + Y_N");
        }
    }
}

/// The state's arguments and columns.
#[derive(Debug)]
struct Case {
    theta: Vec<f64>,
    dtheta: Vec<f64>,
    ddtheta: Vec<f64>,
}

impl Case {
    fn args(&self) -> Vec<String> {
        let mut args = Vec::new();
        for (flag, v) in [
            ("--theta", &self.theta),
            ("--dtheta", &self.dtheta),
            ("--ddtheta", &self.ddtheta),
        ] {
            args.push(flag.to_owned());
            args.push(list(v));
        }
        args
    }

    fn cols(&self) -> [Col<f64>; 3] {
        [&self.theta, &self.dtheta, &self.ddtheta].map(|v| Col::from_fn(v.len(), |i| v[i]))
    }
}

fn case(n: usize) -> impl Strategy<Value = Case> {
    let v = move |r: f64| prop::collection::vec(-r..r, n);
    (v(3.0), v(2.0), v(5.0)).prop_map(|(theta, dtheta, ddtheta)| Case {
        theta,
        dtheta,
        ddtheta,
    })
}

/// Runs `inspect` on `model_args`, the state of `case` and `phi` (if any).
fn inspect_case(model_args: &[&str], case: &Case, phi: Option<&[f64]>) -> Value {
    let mut args: Vec<String> = ["inspect"]
        .iter()
        .chain(model_args)
        .map(|s| s.to_string())
        .collect();
    args.extend(case.args());
    if let Some(phi) = phi {
        args.extend(["--phi".to_owned(), list(phi)]);
    }
    let report = inspect(&args.iter().map(String::as_str).collect::<Vec<_>>());
    for (key, v) in [
        ("theta", &case.theta),
        ("dtheta", &case.dtheta),
        ("ddtheta", &case.ddtheta),
    ] {
        assert_eq!(numbers(&report[key], key), *v, "{key} echoed");
    }
    report
}

fn paper_expected(phi: ColRef<'_, f64>, state: &[Col<f64>; 3]) -> Expected {
    let task = PlanarTaskMap::new(&PaperArm::LINK_LENGTHS, PlanarTask::Position).unwrap();
    let [theta, dtheta, ddtheta] = state.each_ref().map(Col::as_ref);
    expected(
        &PaperArm,
        &task,
        phi,
        [theta, dtheta, ddtheta],
        |ws, mut y, mut tau| {
            let (mut y_n, mut m) = (Mat::zeros(3, 9), Mat::zeros(3, 3));
            PaperArm
                .inertia_regressor(ws, theta, ddtheta, y.as_mut())
                .unwrap();
            PaperArm
                .nonlinear_regressor(ws, theta, dtheta, y_n.as_mut())
                .unwrap();
            y += &y_n;
            PaperArm.inertia(ws, theta, phi, m.as_mut()).unwrap();
            PaperArm
                .nonlinear(ws, theta, dtheta, phi, tau.as_mut())
                .unwrap();
            tau += &m * ddtheta;
        },
    )
}

fn panda() -> ChainDynamics {
    let chain = SerialChain::from_urdf_file(PANDA, "panda_tool").unwrap();
    ChainDynamics::new(chain, Friction::Viscous).unwrap()
}

fn panda_expected(
    dynamics: &ChainDynamics,
    phi: ColRef<'_, f64>,
    state: &[Col<f64>; 3],
) -> Expected {
    let task = ChainTaskMap::new(dynamics.chain()).unwrap();
    let [theta, dtheta, ddtheta] = state.each_ref().map(Col::as_ref);
    expected(
        dynamics,
        &task,
        phi,
        [theta, dtheta, ddtheta],
        |ws, y, tau| {
            dynamics.regressor(ws, theta, dtheta, ddtheta, y).unwrap();
            dynamics
                .inverse_dynamics(ws, theta, dtheta, ddtheta, phi, tau)
                .unwrap();
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// The paper's arm with its φ (or a scaled one through `--phi`).
    #[test]
    fn paper_arm_equals_library(case in case(3), scale in prop::option::of(0.1..2.0f64)) {
        let own = PaperArm::printed_parameters();
        let phi = Col::from_fn(9, |i| own[i] * scale.unwrap_or(1.0));
        let given: Vec<f64> = phi.iter().copied().collect();
        let report = inspect_case(&["--model", "paper"], &case, scale.map(|_| given.as_slice()));
        prop_assert_eq!(&report["model"], "paper");
        prop_assert_eq!(report["n"].as_u64(), Some(3));
        prop_assert_eq!(report["p"].as_u64(), Some(9));
        assert_equal(&report, &paper_expected(phi.as_ref(), &case.cols()));
        assert_identities(&report);
    }

    /// The embedded Panda with its φ (or a perturbed one through `--phi`).
    #[test]
    fn panda_equals_library(case in case(7), perturb in prop::option::of(prop::collection::vec(0.5..1.5f64, 77))) {
        let dynamics = panda();
        let own = dynamics.parameters();
        let phi = match &perturb {
            Some(k) => Col::from_fn(77, |i| own[i] * k[i] + 0.01 * k[i]),
            None => own,
        };
        let given: Vec<f64> = phi.iter().copied().collect();
        // A perturbed φ need not be physically consistent: it is asked for.
        let report = inspect_case(&["--model", "panda", "--non-physical"], &case, perturb.as_ref().map(|_| given.as_slice()));
        prop_assert_eq!(&report["model"], "panda");
        prop_assert_eq!(&report["tool"], "panda_tool");
        prop_assert_eq!(report["n"].as_u64(), Some(7));
        prop_assert_eq!(report["p"].as_u64(), Some(77));
        assert_equal(&report, &panda_expected(&dynamics, phi.as_ref(), &case.cols()));
        assert_identities(&report);
    }
}

/// The parameter names follow the documented order of φ.
#[test]
fn parameter_names_follow_the_order_of_phi() {
    let names = |model: &str, n: usize| {
        let theta = list(&vec![0.0; n]);
        let report = inspect(&["inspect", "--model", model, "--theta", &theta]);
        report["parameters"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap().to_owned())
            .collect::<Vec<_>>()
    };
    let paper = names("paper", 3);
    assert_eq!(paper[..6], ["phi1", "phi2", "phi3", "phi4", "phi5", "phi6"]);
    assert_eq!(paper[6..], ["joint1.fv", "joint2.fv", "joint3.fv"]);
    let chain = names("panda", 7);
    assert_eq!(chain.len(), 77);
    assert_eq!(chain[0], "body1.m");
    assert_eq!(chain[21], "body3.mcx");
    assert_eq!(chain[69], "body7.Izz");
    assert_eq!(chain[71], "joint2.fv");
    // Body 3's mass is where the name says: the URDF's panda_link3 mass.
    let phi = numbers(
        &inspect(&["inspect", "--model", "panda", "--theta", &list(&[0.0; 7])])["phi"],
        "phi",
    );
    assert_eq!(phi[20], panda().chain().bodies()[2].mass);
}

/// `--states` with several states: one report per state, in order, each the
/// same as the single-state run; missing rates are zero.
#[test]
fn states_file_gives_one_report_per_state() {
    let cases = [
        Case {
            theta: vec![0.5, 0.5, 3.3],
            dtheta: vec![0.1, -0.2, 0.3],
            ddtheta: vec![1.0, 0.5, -2.0],
        },
        Case {
            theta: vec![1.0, -0.25, 0.125],
            dtheta: vec![0.0; 3],
            ddtheta: vec![0.0; 3],
        },
        Case {
            theta: vec![-2.0, 1.5, 0.1],
            dtheta: vec![2.0, 0.0, -1.0],
            ddtheta: vec![0.0, 3.0, 0.0],
        },
    ];
    let text = format!(
        r#"[{{"theta": [{}], "dtheta": [{}], "ddtheta": [{}]}}, {{"theta": [{}]}}, {{"ddtheta": [{}], "theta": [{}], "dtheta": [{}]}}]"#,
        list(&cases[0].theta),
        list(&cases[0].dtheta),
        list(&cases[0].ddtheta),
        list(&cases[1].theta),
        list(&cases[2].ddtheta),
        list(&cases[2].theta),
        list(&cases[2].dtheta),
    );
    let path = temp_file("inspect_states.json", &text);
    let all = inspect(&[
        "inspect",
        "--model",
        "paper",
        "--states",
        path.to_str().unwrap(),
    ]);
    let all = all.as_array().expect("an array for --states");
    assert_eq!(all.len(), cases.len());
    for (report, case) in all.iter().zip(&cases) {
        assert_eq!(*report, inspect_case(&["--model", "paper"], case, None));
    }
}

/// `--urdf robots/panda.urdf --tool panda_tool` is the embedded Panda.
#[test]
fn urdf_file_equals_embedded_panda() {
    let case = Case {
        theta: vec![0.1, -0.4, 0.2, -2.0, 0.3, 1.7, 0.6],
        dtheta: vec![0.5, -0.3, 0.2, 0.4, -0.6, 0.1, 0.9],
        ddtheta: vec![1.0, 2.0, -1.0, 0.5, -0.5, 3.0, -2.0],
    };
    let mut file = inspect_case(&["--urdf", PANDA, "--tool", "panda_tool"], &case, None);
    let mut embedded = inspect_case(&["--model", "panda"], &case, None);
    assert_eq!(file["model"], PANDA);
    assert_eq!(embedded["model"], "panda");
    file.as_object_mut().unwrap().remove("model");
    embedded.as_object_mut().unwrap().remove("model");
    assert_eq!(file, embedded);
}

/// Runs a bad command: exit code 2, nothing on stdout, one line on stderr
/// that contains `names`.
fn assert_refused(args: &[&str], names: &str) {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?} wrote to stdout");
    assert_eq!(
        stderr.lines().count(),
        1,
        "{args:?}: not one line: {stderr}"
    );
    assert!(
        stderr.contains(names),
        "{args:?}: {stderr:?} does not name {names:?}"
    );
}

#[test]
fn bad_input_exits_2_and_names_the_problem() {
    let paper = ["inspect", "--model", "paper"];
    fn with<'a>(paper: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
        [paper, extra].concat()
    }
    assert_refused(
        &with(&paper, &["--theta", "0,0,0", "--thetas", "1"]),
        "unknown option \"--thetas\"",
    );
    assert_refused(
        &with(&paper, &["--theta", "1,2"]),
        "--theta has 2 values, the model needs 3",
    );
    assert_refused(
        &with(&paper, &["--theta", "1,2,3", "--ddtheta", "1,2,3,4"]),
        "--ddtheta has 4 values",
    );
    assert_refused(
        &with(&paper, &["--theta", "1,2,3", "--phi", "1,2"]),
        "--phi has 2 values, the model needs 9",
    );
    assert_refused(
        &with(&paper, &["--theta", "1,NaN,3"]),
        "--theta: entry 1 is not finite (NaN)",
    );
    assert_refused(
        &with(&paper, &["--theta", "1,2,3", "--dtheta", "0,0,-inf"]),
        "--dtheta: entry 2 is not finite (-inf)",
    );
    assert_refused(
        &with(&paper, &["--theta", "1,x,3"]),
        "--theta: entry 1 (\"x\") is not a number",
    );
    assert_refused(&with(&paper, &["--theta"]), "--theta needs a value");
    assert_refused(
        &with(&paper, &["--theta", "1,2,3", "--theta", "1,2,3"]),
        "--theta is given twice",
    );
    assert_refused(
        &with(&paper, &["--theta", "1,2,3", "--dtheta", "1e200,0,0"]),
        "the result is not finite",
    );
    assert_refused(
        &["inspect", "--model", "kuka", "--theta", "0"],
        "unknown model \"kuka\"",
    );
    assert_refused(&["inspect", "--theta", "0"], "no model");
    assert_refused(&paper, "no state");
    assert_refused(
        &["inspect", "--urdf", PANDA, "--theta", "0"],
        "--urdf needs --tool",
    );
    assert_refused(&["inspect"], "no model");
    assert_refused(&["inspct"], "unknown command \"inspct\"");
    assert_refused(&[], "no command");

    // Files: unreadable, malformed, a state of the wrong length, NaN.
    let missing = format!("{}/no_such_states.json", env!("CARGO_TARGET_TMPDIR"));
    assert_refused(
        &with(&paper, &["--states", &missing]),
        "cannot read states file",
    );
    for (name, text, names) in [
        (
            "inspect_malformed.json",
            "[{\"theta\": [1, 2, 3]",
            "malformed JSON",
        ),
        (
            "inspect_unknown_field.json",
            "[{\"theta\": [1, 2, 3], \"omega\": [0]}]",
            "unknown field `omega`",
        ),
        (
            "inspect_short.json",
            "[{\"theta\": [1, 2, 3]}, {\"theta\": [1, 2]}]",
            "state 1: theta has 2 values",
        ),
        (
            "inspect_nan.json",
            "[{\"theta\": [1, 2, 3], \"dtheta\": [0, NaN, 0]}]",
            "malformed JSON",
        ),
        (
            "inspect_huge.json",
            "[{\"theta\": [1, 2, 1e400]}]",
            "malformed JSON",
        ),
        ("inspect_empty.json", "[]", "no states"),
    ] {
        let path = temp_file(name, text);
        assert_refused(&with(&paper, &["--states", path.to_str().unwrap()]), names);
    }

    // Models: an unknown tool frame, a missing URDF, a non-physical link, too few joints.
    assert_refused(
        &[
            "inspect", "--urdf", PANDA, "--tool", "gripper", "--theta", "0",
        ],
        "unknown frame \"gripper\"",
    );
    assert_refused(
        &[
            "inspect", "--model", "panda", "--tool", "gripper", "--theta", "0",
        ],
        "unknown frame \"gripper\"",
    );
    assert_refused(
        &["inspect", "--urdf", &missing, "--tool", "t", "--theta", "0"],
        "No such file",
    );
    let urdf = std::fs::read_to_string(PANDA)
        .unwrap()
        .replace("<mass value=\"7.35522e-01\"/>", "<mass value=\"-1\"/>");
    assert_ne!(
        urdf,
        std::fs::read_to_string(PANDA).unwrap(),
        "the fixture edit took"
    );
    let bad = temp_file("inspect_negative_mass.urdf", &urdf);
    assert_refused(
        &[
            "inspect",
            "--urdf",
            bad.to_str().unwrap(),
            "--tool",
            "panda_tool",
            "--theta",
            "0",
        ],
        "mass = -1",
    );
}

/// Issue 12: a chain that is not redundant (joints 4 to 7 fixed: three
/// joints for a 3-D position) is inspected; the task quantities are printed.
#[test]
fn issue_12_non_redundant_chain_is_inspected() {
    let mut three = std::fs::read_to_string(PANDA).unwrap();
    for j in 4..=7 {
        let joint = format!("<joint name=\"panda_joint{j}\" type=");
        three = three.replace(
            &format!("{joint}\"revolute\""),
            &format!("{joint}\"fixed\""),
        );
    }
    let short = temp_file("inspect_three_joints.urdf", &three);
    let report = inspect(&[
        "inspect",
        "--urdf",
        short.to_str().unwrap(),
        "--tool",
        "panda_tool",
        "--theta",
        "0.1,-0.4,0.3",
        "--dtheta",
        "0.2,0.1,-0.3",
    ]);
    assert_eq!(report["n"].as_u64(), Some(3));
    assert_eq!(json_mat(&report, "J").nrows(), 3);
    assert_eq!(json_mat(&report, "J").ncols(), 3);
    assert_identities(&report);
}

#[test]
fn help_prints_usage() {
    for args in [
        &["--help"][..],
        &["inspect", "--help"],
        &["inspect", "--model", "paper", "-h"],
    ] {
        let out = run(args);
        assert!(out.status.success(), "{args:?}");
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.contains("inspect"), "{args:?}: {text}");
    }
    let text = String::from_utf8(run(&["inspect", "--help"]).stdout).unwrap();
    for flag in [
        "--model",
        "--urdf",
        "--tool",
        "--phi",
        "--theta",
        "--dtheta",
        "--ddtheta",
        "--states",
    ] {
        assert!(text.contains(flag), "--help does not mention {flag}");
    }
}

/// The iiwa-like fixture of the model crate (root link with an inertia, a
/// massless dummy tool link with a tiny one), Coulomb friction 0.7 N·m on
/// every joint.
fn iiwa_with_friction() -> PathBuf {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/robot-model/tests/urdf/iiwa_like.urdf"
    ))
    .unwrap()
    .replace(
        r#"<dynamics damping="0.5"/>"#,
        r#"<dynamics damping="0.5" friction="0.7"/>"#,
    );
    temp_file("inspect_iiwa_friction.urdf", &text)
}

/// Runs a command that must succeed; its report and its stderr lines.
fn inspect_with_warnings(args: &[&str]) -> (Value, Vec<String>) {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{args:?} failed: {stderr}");
    let report = serde_json::from_slice(&out.stdout).unwrap();
    (report, stderr.lines().map(str::to_owned).collect())
}

const IIWA_STATE: [&str; 6] = [
    "--theta",
    "0.1,-0.4,0.3,1.2,-0.5,0.2,0.9",
    "--dtheta",
    "0.2,0.1,-0.3,0.004,-1,0.5,0",
    "--ddtheta",
    "1,-2,0.5,0.3,0,-1,2",
];

#[test]
fn issue_12_coulomb_friction_is_read_into_phi_only_when_asked() {
    let path = iiwa_with_friction();
    let model = [
        "inspect",
        "--urdf",
        path.to_str().unwrap(),
        "--tool",
        "tool0",
    ];
    let (plain, warnings) = inspect_with_warnings(&[&model[..], &IIWA_STATE].concat());
    assert_eq!(plain["p"].as_u64(), Some(77));
    // The root link's inertia and the dummy link are reported, not refused.
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings[0].contains("warning") && warnings[0].contains("lbr_iiwa_link_0"));
    assert!(warnings[1].contains("\"tool0\"") && warnings[1].contains("no mass"));

    let coulomb = [&model[..], &["--coulomb", "0.01"], &IIWA_STATE].concat();
    let (report, _) = inspect_with_warnings(&coulomb);
    assert_eq!(report["p"].as_u64(), Some(84));
    let names: Vec<&str> = report["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(names[77], "joint1.fc");
    assert_eq!(names[83], "joint7.fc");
    let phi = numbers(&report["phi"], "phi");
    assert_eq!(phi[..77], numbers(&plain["phi"], "phi")[..]);
    assert!(phi[77..].iter().all(|&f| f == 0.7), "{:?}", &phi[77..]);
    assert_identities(&report);
    // The friction torque is the difference: 0.7 tanh(θ̇ / 0.01) per joint.
    let (with, without) = (json_col(&report, "tau"), json_col(&plain, "tau"));
    let dtheta = json_col(&report, "dtheta");
    for j in 0..7 {
        let friction = 0.7 * (dtheta[j] / 0.01).tanh();
        assert!((with[j] - without[j] - friction).abs() < 1e-12, "joint {j}");
    }
    assert_refused(
        &[&model[..], &["--coulomb", "0"], &IIWA_STATE].concat(),
        "--coulomb",
    );
    assert_refused(
        &[
            "inspect",
            "--model",
            "paper",
            "--coulomb",
            "0.1",
            "--theta",
            "0,0,0",
        ],
        "--coulomb applies to chains",
    );
}

#[test]
fn issue_12_lock_option_fixes_a_joint() {
    let path = iiwa_with_friction();
    let model = [
        "inspect",
        "--urdf",
        path.to_str().unwrap(),
        "--tool",
        "tool0",
    ];
    let args = [
        &model[..],
        &[
            "--lock",
            "lbr_iiwa_joint_4=0.4",
            "--theta",
            "0.1,-0.4,0.3,-0.5,0.2,0.9",
        ],
    ]
    .concat();
    let (report, _) = inspect_with_warnings(&args);
    assert_eq!(report["n"].as_u64(), Some(6));
    assert_identities(&report);
    let state = ["--theta", "0,0,0,0,0,0"];
    for (lock, names) in [
        ("joint4", "--lock: \"joint4\" is not NAME=VALUE"),
        ("=1", "is not NAME=VALUE"),
        ("lbr_iiwa_joint_4=x", "\"x\" is not a number"),
        ("thumb=0", "unknown joint \"thumb\""),
        ("lbr_iiwa_joint_4=9", "locked position = 9"),
    ] {
        assert_refused(&[&model[..], &["--lock", lock], &state].concat(), names);
    }
}

#[test]
fn issue_12_indefinite_phi_is_refused_unless_asked_for() {
    // φ3 < 0: the paper arm's certificate block K0 is not positive semidefinite.
    let phi = "1.2746,0.5,-0.1,0.3,0.1,0.1,1,1,1";
    let args = [
        "inspect", "--model", "paper", "--theta", "0,0,0", "--phi", phi,
    ];
    assert_refused(&args, "--phi is not physically consistent");
    inspect(&[&args[..], &["--non-physical"]].concat());
    // The Panda's φ with one body's mass negative.
    let mut own: Vec<f64> = panda().parameters().iter().copied().collect();
    own[20] = -own[20];
    let theta = "0,0,0,0,0,0,0";
    let phi = list(&own);
    let args = [
        "inspect", "--model", "panda", "--theta", theta, "--phi", &phi,
    ];
    assert_refused(&args, "block 3 of the inertia certificate");
    inspect(&[&args[..], &["--non-physical"]].concat());
}

#[test]
fn issue_12_sizes_over_the_limits_are_refused_before_allocating() {
    let mut xml = String::from("<robot name=\"long\"><link name=\"l0\"/>");
    for i in 1..=300 {
        xml += &format!(
            r#"<link name="l{i}"/><joint name="j{i}" type="continuous"><origin xyz="0 0 0.1"/><parent link="l{p}"/><child link="l{i}"/></joint>"#,
            p = i - 1
        );
    }
    let path = temp_file("inspect_300_joints.urdf", &(xml + "</robot>"));
    assert_refused(
        &[
            "inspect",
            "--urdf",
            path.to_str().unwrap(),
            "--tool",
            "l300",
            "--theta",
            "0",
        ],
        "300 joints, more than inspect's limit of 256",
    );
    let many = format!(
        "[{}{{\"theta\": [0, 0, 0]}}]",
        "{\"theta\": [0, 0, 0]},".repeat(10_000)
    );
    let path = temp_file("inspect_many_states.json", &many);
    assert_refused(
        &[
            "inspect",
            "--model",
            "paper",
            "--states",
            path.to_str().unwrap(),
        ],
        "10001 states, more than the limit of 10000",
    );
    #[cfg(target_os = "linux")]
    assert_refused(
        &["inspect", "--model", "paper", "--states", "/dev/zero"],
        "more than the limit of 16777216 bytes",
    );
}
