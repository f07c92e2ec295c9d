//! `ChainScenario`'s URDF options: a locked joint leaves the chain (the
//! scenario then describes the remaining joints), and the reader's warnings
//! come back with the setup instead of being dropped.

use selfmotion_model::Dynamics;
use selfmotion_model::chain::UrdfOptions;
use selfmotion_sim::{ChainEstimate, ChainScenario, Dopri5Options, RobotSource, simulate};

const PANDA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/panda.urdf");

fn panda() -> ChainScenario {
    ChainScenario::panda(RobotSource::File(PANDA.into()), 2.0, 0.02).unwrap()
}

#[test]
fn a_locked_joint_leaves_the_chain_and_the_loop_runs_on_the_rest() {
    let full = panda().setup().unwrap();
    assert_eq!(full.dynamics.dof(), 7);
    assert!(full.warnings.is_empty(), "{:?}", full.warnings);

    let mut scenario = panda();
    scenario.urdf = UrdfOptions::default().lock("panda_joint7", 0.3);
    // Seven values for six joints: refused, naming θ(t0).
    let message = scenario.setup().unwrap_err().to_string();
    assert!(message.contains("theta0"), "{message}");
    scenario.theta0.truncate(6);
    scenario.dtheta0.truncate(6);
    scenario.initial_estimate = ChainEstimate::BodyFactors(vec![0.8, 1.3, 0.7, 1.2, 0.75, 1.25]);
    let setup = scenario.setup().unwrap();
    assert_eq!(setup.dynamics.dof(), 6);
    // The locked joint's body rides on body 6: the chain keeps the mass.
    let mass = |chain: &selfmotion_model::chain::SerialChain| -> f64 {
        chain.bodies().iter().map(|b| b.mass).sum()
    };
    let (m6, m7) = (mass(setup.dynamics.chain()), mass(full.dynamics.chain()));
    assert!((m6 - m7).abs() < 1e-12 * m7, "{m6} against {m7}");

    let (mut closed_loop, y0) = scenario.build().unwrap();
    let options = Dopri5Options {
        rtol: 1e-8,
        atol: 1e-10,
        ..Default::default()
    };
    let run = simulate(&mut closed_loop, &y0, 0.0, 0.2, 0.05, options).unwrap();
    assert!(run.completed(), "{:?}", run.failure);
}

#[test]
fn the_readers_warnings_come_back_with_the_setup() {
    // The Panda with an inertia on its root link, which a fixed base ignores.
    let xml = std::fs::read_to_string(PANDA).unwrap();
    let root = r#"<link name="panda_link0"/>"#;
    assert!(
        xml.contains(root),
        "the shipped Panda's root link has no inertia"
    );
    let with_root_inertia = xml.replace(
        root,
        r#"<link name="panda_link0"><inertial><mass value="4.0"/><origin xyz="0 0 0.05"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>"#,
    );
    let mut scenario = panda();
    scenario.robot = RobotSource::Text(with_root_inertia);
    let setup = scenario.setup().unwrap();
    assert_eq!(setup.warnings.len(), 1, "{:?}", setup.warnings);
    assert!(
        setup.warnings[0].to_string().contains("panda_link0"),
        "{}",
        setup.warnings[0]
    );
}
