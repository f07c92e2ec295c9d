//! The estimation layer offline: identify the paper arm's parameters from a
//! logged run by batch least squares on the filtered regressor.
//!
//! Reads `examples/data/paper_arm_run.csv` (t, θ, θ̇, τ of the paper's closed
//! loop without sub-task, 10 s sampled every 25 ms; made by the
//! `record_paper_run` example) and drives the filters of
//! `selfmotion-estimation`'s [`Estimator`] with it: the filtered regressor
//! `Y_f` (31, ERRATA E2) and the filtered torque `τ_f` (32), which satisfy
//! `τ_f = Y_f φ` (A3) without `θ̈`. At every sample it adds `Y_fᵀY_f` and
//! `Y_fᵀτ_f` to the normal equations; every second it solves them (Cholesky)
//! for `φ̂ = argmin Σ|τ_f − Y_f φ|²` and prints the parameter error
//! `|φ̂ − φ|` shrinking from that of `φ̂(t0) = ½φ`. The adaptive update
//! (46)–(47) is held still (φ̂ stays at `½φ`, which only sets `M̂`; the
//! filters do not depend on it): integrated with fixed Runge–Kutta steps
//! between the samples (1 ms and 2.5 ms tried), its projection onto the
//! admissible set let φ̂ leave the set within a few seconds (`M̂`
//! indefinite); the online runs integrate it with DOPRI5's adaptive steps.
//!
//! Between samples θ and θ̇ come from the cubic Hermite interpolant of the
//! samples (θ̇ is then the derivative of θ, as the filter of ERRATA E2
//! assumes) and τ is linear; the filters are integrated with ten classical
//! Runge–Kutta steps per interval. The largest identity residual
//! `|τ_f − Y_f φ|` with the true φ so far, printed too, is what the sampling
//! costs (the same run's log from 10 to 15 s, whose torque changes by up to
//! 24 N·m in 10 ms, cannot be followed at this rate). Uses
//! `selfmotion-estimation` and the model layer below it only.
//!
//! Run with `cargo run --release --example estimation_offline` (or pass
//! another log with the same columns as the first argument).

use selfmotion_estimation::faer::linalg::solvers::Solve;
use selfmotion_estimation::faer::{Col, ColRef, Mat, Side};
use selfmotion_estimation::{AdmissibleSet, EstimationError, Estimator, EstimatorSettings};
use selfmotion_model::{Dynamics, PaperArm};

const N: usize = 3;

/// Classical Runge–Kutta steps per logged interval.
const SUBSTEPS: usize = 10;

/// Seconds of log between two least-squares solutions.
const REPORT_EVERY: f64 = 1.0;

/// One logged sample: time (s), θ (rad), θ̇ (rad/s), τ (N·m).
struct Sample {
    t: f64,
    theta: [f64; N],
    dtheta: [f64; N],
    tau: [f64; N],
}

/// Parses the log; the header must be `t,theta1..3,dtheta1..3,tau1..3`.
fn read_log(text: &str) -> Result<Vec<Sample>, String> {
    let mut lines = text.lines();
    let expected = "t,theta1,theta2,theta3,dtheta1,dtheta2,dtheta3,tau1,tau2,tau3";
    match lines.next() {
        Some(header) if header.trim() == expected => {}
        other => return Err(format!("header {other:?}, expected {expected:?}")),
    }
    let mut samples = Vec::new();
    for (row, line) in lines.enumerate() {
        let values = line
            .split(',')
            .map(|field| field.trim().parse::<f64>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("row {}: {e}", row + 1))?;
        if values.len() != 1 + 3 * N || values.iter().any(|v| !v.is_finite()) {
            return Err(format!(
                "row {}: expected {} finite values",
                row + 1,
                1 + 3 * N
            ));
        }
        let pick = |k: usize| std::array::from_fn(|i| values[1 + k * N + i]);
        samples.push(Sample {
            t: values[0],
            theta: pick(0),
            dtheta: pick(1),
            tau: pick(2),
        });
    }
    if samples.len() < 2 || samples.windows(2).any(|w| w[1].t <= w[0].t) {
        return Err("the log needs at least two samples at increasing times".into());
    }
    Ok(samples)
}

/// θ, θ̇ and τ at `s ∈ [0, 1]` of the interval from `a` to `b`: cubic Hermite
/// for θ (with its derivative for θ̇), linear for τ.
fn interpolate(a: &Sample, b: &Sample, s: f64) -> (Col<f64>, Col<f64>, Col<f64>) {
    let h = b.t - a.t;
    let (s2, s3) = (s * s, s * s * s);
    let (h00, h10, h01, h11) = (
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    );
    let (d00, d10, d01, d11) = (
        6.0 * s2 - 6.0 * s,
        3.0 * s2 - 4.0 * s + 1.0,
        -6.0 * s2 + 6.0 * s,
        3.0 * s2 - 2.0 * s,
    );
    let theta = Col::from_fn(N, |i| {
        h00 * a.theta[i] + h10 * h * a.dtheta[i] + h01 * b.theta[i] + h11 * h * b.dtheta[i]
    });
    let dtheta = Col::from_fn(N, |i| {
        (d00 * a.theta[i] + d01 * b.theta[i]) / h + d10 * a.dtheta[i] + d11 * b.dtheta[i]
    });
    let tau = Col::from_fn(N, |i| (1.0 - s) * a.tau[i] + s * b.tau[i]);
    (theta, dtheta, tau)
}

/// The filters' derivative at `y` for the interpolated `(θ, θ̇, τ)`: the
/// estimator's, with the update (φ̂̇, Ṙ) held at zero.
fn filter_rate(
    est: &mut Estimator,
    ws: &mut <PaperArm as Dynamics>::Workspace,
    y: &[f64],
    (theta, dtheta, tau): (Col<f64>, Col<f64>, Col<f64>),
    dy: &mut [f64],
) -> Result<(), EstimationError> {
    est.evaluate(&PaperArm, ws, theta.as_ref(), dtheta.as_ref(), y)?;
    est.write_derivative(tau.as_ref(), y, dy)?;
    let layout = est.layout();
    dy[layout.parameters()].fill(0.0);
    dy[layout.gain()].fill(0.0);
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/examples/data/paper_arm_run.csv"
        )
        .into()
    });
    let log = read_log(&std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?)?;

    let arm = PaperArm;
    let phi = PaperArm::parameters_from_links(&PaperArm::links());
    let p = phi.nrows();
    // μ = ε = 0.001: the true φ and ½φ both lie in the admissible set.
    let set = AdmissibleSet::new(arm.inertia_certificate(), 1e-3, 1e-3)?;
    let mut est = Estimator::new(N, p, EstimatorSettings::default(), set)?;
    let mut ws = arm.workspace();
    let layout = est.layout();

    let (theta0, dtheta0, _) = interpolate(&log[0], &log[1], 0.0);
    let phi_hat0 = Col::from_fn(p, |i| 0.5 * phi[i]);
    let mut state = vec![0.0; layout.dim()];
    est.initial_state(
        &arm,
        &mut ws,
        theta0.as_ref(),
        dtheta0.as_ref(),
        phi_hat0.as_ref(),
        Mat::<f64>::identity(p, p).as_ref(),
        &mut state,
    )?;

    // Normal equations Σ Y_fᵀY_f φ = Σ Y_fᵀτ_f over the samples so far.
    let mut information = Mat::<f64>::zeros(p, p);
    let mut moment = Col::<f64>::zeros(p);

    let dim = state.len();
    let mut k = [
        vec![0.0; dim],
        vec![0.0; dim],
        vec![0.0; dim],
        vec![0.0; dim],
    ];
    let mut y = vec![0.0; dim];
    let mut worst_residual = 0.0_f64;
    println!(
        "{:>5}  {:>10}  {:>14}",
        "t (s)", "|φ̂ − φ|", "max |τ_f − Y_f φ|"
    );
    println!(
        "{:5.1}  {:10.3e}  (φ̂ = ½φ, before any data)",
        log[0].t,
        (&phi_hat0 - &phi).norm_l2()
    );
    let mut next_report = log[0].t + REPORT_EVERY;
    for w in log.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let h = (b.t - a.t) / SUBSTEPS as f64;
        for step in 0..SUBSTEPS {
            let s = step as f64 / SUBSTEPS as f64;
            let ds = 1.0 / SUBSTEPS as f64;
            for (stage, (offset, weight)) in [(0.0, 0.0), (0.5, 0.5), (0.5, 0.5), (1.0, 1.0)]
                .into_iter()
                .enumerate()
            {
                if stage > 0 {
                    for ((yi, si), ki) in y.iter_mut().zip(&state).zip(&k[stage - 1]) {
                        *yi = si + weight * h * ki;
                    }
                } else {
                    y.copy_from_slice(&state);
                }
                filter_rate(
                    &mut est,
                    &mut ws,
                    &y,
                    interpolate(a, b, s + offset * ds),
                    &mut k[stage],
                )?;
            }
            for i in 0..dim {
                state[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
            }
        }
        let (theta, dtheta, _) = interpolate(a, b, 1.0);
        est.evaluate(&arm, &mut ws, theta.as_ref(), dtheta.as_ref(), &state)?;
        let y_f = est.filtered_regressor();
        let tau_f = ColRef::from_slice(&state[layout.filtered_torque()]);
        information += y_f.transpose() * y_f;
        moment += y_f.transpose() * tau_f;
        worst_residual = worst_residual.max(est.filter_residual(&state, phi.as_ref())?);
        if b.t >= next_report - 1e-9 {
            next_report += REPORT_EVERY;
            match information.llt(Side::Lower) {
                Ok(llt) => {
                    let phi_hat = llt.solve(&moment);
                    println!(
                        "{:5.1}  {:10.3e}  {:14.3e}",
                        b.t,
                        (&phi_hat - &phi).norm_l2(),
                        worst_residual
                    );
                }
                Err(_) => println!("{:5.1}  not yet identifiable (Σ Y_fᵀY_f singular)", b.t),
            }
        }
    }
    Ok(())
}
