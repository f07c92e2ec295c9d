//! Runs N steps of the paper's controller (n = 3, m = 2, joint limits) at two
//! alternating states, for instruction counts of one step under callgrind:
//!
//! ```text
//! cargo build --release --workspace --example step_instructions
//! valgrind --tool=callgrind target/release/examples/step_instructions 1000
//! valgrind --tool=callgrind target/release/examples/step_instructions 3000
//! ```
//!
//! One step costs (Ir(3000) − Ir(1000)) / 2000 instructions; the difference
//! removes the set-up. Unlike timings, the count does not depend on how busy
//! the machine is.
use faer::{Col, Mat};
use selfmotion_control::{Controller, EstimatorChoice, Gains, JointLimits, Reference};
use selfmotion_estimation::AdmissibleSet;
use selfmotion_kinematics::{PlanarTask, PlanarTaskMap};
use selfmotion_model::PaperArm;
use std::hint::black_box;

fn main() {
    let steps: usize = match std::env::args().nth(1).map(|a| a.parse()) {
        Some(Ok(steps)) => steps,
        _ => {
            eprintln!("usage: step_instructions STEPS");
            std::process::exit(2);
        }
    };
    let task = PlanarTaskMap::new(&PaperArm::LINK_LENGTHS, PlanarTask::Position).unwrap();
    let limits = JointLimits::new(&[0.5, 0.5, 0.1], &[2.0, 2.0, 6.0]).unwrap();
    let set = AdmissibleSet::new(PaperArm.inertia_certificate(), 1e-3, 1e-3).unwrap();
    let mut ctl = Controller::new(
        PaperArm,
        task,
        limits,
        Gains::paper(),
        set,
        EstimatorChoice::default(),
    )
    .unwrap();
    let phi = PaperArm::parameters_from_links(&PaperArm::links());
    let half = Col::from_fn(9, |i| 0.5 * phi[i]);
    let theta0 = Col::from_fn(3, |i| [0.6, 0.6, 3.3][i]);
    let dtheta = Col::from_fn(3, |i| 0.2 - 0.05 * i as f64);
    let mut state = vec![0.0; ctl.layout().dim()];
    ctl.initial_state(
        theta0.as_ref(),
        dtheta.as_ref(),
        half.as_ref(),
        Mat::identity(9, 9).as_ref(),
        &mut state,
    )
    .unwrap();
    let info = ctl.layout().gain().start;
    let mut state2 = state.clone();
    state2[info] += 1e-3;
    let thetas = [theta0.clone(), Col::from_fn(3, |i| theta0[i] + 1e-3)];
    let x_d = Col::from_fn(2, |i| [0.3, 0.5][i]);
    let dx_d = Col::from_fn(2, |i| 0.05 * (i as f64 + 1.0));
    let ddx_d = Col::from_fn(2, |i| -0.005 * i as f64);
    let mut dstate = vec![0.0; state.len()];
    for k in 0..steps {
        let reference = Reference {
            position: black_box(x_d.as_ref()),
            velocity: dx_d.as_ref(),
            acceleration: ddx_d.as_ref(),
        };
        let s = if k % 2 == 0 { &state } else { &state2 };
        ctl.step(
            black_box(thetas[k % 2].as_ref()),
            black_box(dtheta.as_ref()),
            reference,
            black_box(s),
            &mut dstate,
        )
        .unwrap();
    }
    // Printed so that the steps cannot be optimized away.
    println!("{}", dstate[0] + ctl.torque()[0]);
}
