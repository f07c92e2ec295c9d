//! Evaluates the inertia matrix `M(θ;φ)` of the shipped Franka Emika Panda
//! (robots/panda.urdf, n = 7) N times at two alternating `θ`, for instruction
//! counts of one evaluation under callgrind:
//!
//! ```text
//! cargo build --release --workspace --example inertia_instructions
//! valgrind --tool=callgrind target/release/examples/inertia_instructions 1000
//! valgrind --tool=callgrind target/release/examples/inertia_instructions 3000
//! ```
//!
//! One evaluation costs (Ir(3000) − Ir(1000)) / 2000 instructions; the
//! difference removes the set-up (URDF parsing). Alternating `θ` defeats the
//! workspace's pose cache, as a controller meeting a new `θ` every step does.
use faer::{Col, Mat};
use selfmotion_model::chain::SerialChain;
use selfmotion_model::{ChainDynamics, Dynamics, Friction};
use std::hint::black_box;

fn main() {
    let calls: usize = match std::env::args().nth(1).map(|a| a.parse()) {
        Some(Ok(calls)) => calls,
        _ => {
            eprintln!("usage: inertia_instructions CALLS");
            std::process::exit(2);
        }
    };
    let chain =
        SerialChain::from_urdf_str(include_str!("../../../robots/panda.urdf"), "panda_tool")
            .expect("the shipped Panda URDF parses");
    let model = ChainDynamics::new(chain, Friction::Viscous).expect("viscous friction is valid");
    let n = model.dof();
    let phi = model.parameters();
    let thetas = [
        Col::<f64>::from_fn(n, |i| 0.3 + 0.4 * i as f64),
        Col::<f64>::from_fn(n, |i| 0.3 + 0.4 * i as f64 + 1e-9),
    ];
    let mut ws = model.workspace();
    let mut m = Mat::<f64>::zeros(n, n);
    for call in 0..calls {
        model
            .inertia(
                &mut ws,
                black_box(thetas[call % 2].as_ref()),
                black_box(phi.as_ref()),
                m.as_mut(),
            )
            .expect("inputs of the right sizes");
        black_box(&m);
    }
    println!("M[0][0] = {}", m[(0, 0)]);
}
