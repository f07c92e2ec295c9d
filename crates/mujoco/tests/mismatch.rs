//! Each mismatch knob changes what MuJoCo applies, by exactly what it says,
//! and nothing else changes: armature on the diagonal of `M`, damping as
//! `−b θ̇`, friction loss bounded by its level, drive torque limits as a
//! clamp (and no clamp at all without them, whatever the URDF's `effort`),
//! joint limits as constraints only when asked.

mod common;

use common::{model_dynamics, panda_chain, panda_model, panda_plant};
use faer::{Col, ColRef};
use selfmotion_mujoco::{Forward, PlantSettings};
use selfmotion_sim::Plant;

const THETA: [f64; 7] = [0.3, -0.5, -0.4, -2.2, 0.4, 1.3, 2.3];
const DTHETA: [f64; 7] = [0.4, -0.3, 0.5, -0.6, 0.7, -0.8, 0.9];
const TAU: [f64; 7] = [3.0, -20.0, 1.0, 10.0, 0.5, -0.7, 0.2];

fn forward(settings: PlantSettings, theta: &[f64], dtheta: &[f64], tau: &[f64]) -> Forward {
    panda_plant(settings).forward(theta, dtheta, tau).unwrap()
}

fn exact() -> PlantSettings {
    PlantSettings::exact(&panda_chain())
}

#[test]
fn armature_adds_exactly_itself_to_the_diagonal_of_m() {
    let armature = [0.31, 0.29, 0.27, 0.25, 0.13, 0.11, 0.09];
    let mut settings = exact();
    settings.mismatch.armature = armature.to_vec();
    let m0 = forward(exact(), &THETA, &DTHETA, &TAU).inertia;
    let m1 = forward(settings, &THETA, &DTHETA, &TAU).inertia;
    for r in 0..7 {
        for c in 0..7 {
            if r == c {
                // One rounding of the sum M_ii + a_i.
                let err = (m1[(r, r)] - m0[(r, r)] - armature[r]).abs();
                assert!(
                    err <= 2.0 * f64::EPSILON * m1[(r, r)],
                    "M[{r},{r}] off by {err:e}"
                );
            } else {
                assert_eq!(m1[(r, c)], m0[(r, c)], "off-diagonal M[{r},{c}] changed");
            }
        }
    }
}

#[test]
fn damping_is_minus_b_times_the_rate() {
    let b = [2.0, 1.5, 1.0, 0.8, 0.5, 0.3, 0.1];
    let mut settings = exact();
    settings.mismatch.damping = b.to_vec();
    let f = forward(settings, &THETA, &DTHETA, &TAU);
    for i in 0..7 {
        assert_eq!(f.passive[i], -b[i] * DTHETA[i], "joint {i}");
    }
    let (m, n) = model_dynamics(&panda_model(), &THETA, &DTHETA);
    let rhs = Col::from_fn(7, |i| TAU[i] - n[i] - b[i] * DTHETA[i]);
    let residual = (&m * &f.acceleration - &rhs).norm_l2() / rhs.norm_l2();
    assert!(
        residual <= 1e-12,
        "M qacc = tau - N - b dtheta to {residual:e}"
    );
    assert!(exact_forward().passive.norm_l2() == 0.0);
}

fn exact_forward() -> Forward {
    forward(exact(), &THETA, &DTHETA, &TAU)
}

#[test]
fn friction_loss_opposes_sliding_at_its_level() {
    let level = [4.0, 3.0, 2.0, 1.5, 1.0, 0.5, 0.25];
    let mut settings = exact();
    settings.mismatch.frictionloss = level.to_vec();
    let f = forward(settings, &THETA, &DTHETA, &TAU);
    assert_eq!(f.active_friction, 7);
    for i in 0..7 {
        let force = f.constraint[i];
        // A soft constraint: bounded by its level, opposing the motion, at
        // the level while the joint slides fast.
        assert!(
            force * DTHETA[i] < 0.0,
            "joint {i}: {force} does not oppose {}",
            DTHETA[i]
        );
        assert!(
            force.abs() <= level[i] * (1.0 + 1e-9),
            "joint {i}: |{force}| > {}",
            level[i]
        );
        assert!(
            force.abs() >= 0.99 * level[i],
            "joint {i}: |{force}| well below {}",
            level[i]
        );
    }
    let f0 = exact_forward();
    assert_eq!(f0.active_friction, 0);
    assert_eq!(f0.constraint.norm_l2(), 0.0);
}

#[test]
fn torque_limits_clamp_and_their_absence_clamps_nothing() {
    let effort = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0];
    let command = [100.0, -100.0, 50.0, -50.0, 20.0, -20.0, 5.0];
    let mut settings = exact();
    settings.mismatch.torque_limits = Some(effort.to_vec());
    let clamped = forward(settings.clone(), &THETA, &DTHETA, &command);
    let free = forward(exact(), &THETA, &DTHETA, &command);
    for i in 0..7 {
        assert_eq!(
            clamped.actuator[i],
            command[i].clamp(-effort[i], effort[i]),
            "joint {i}"
        );
        // The URDF's effort (12 N·m on joints 5–7) is not applied unasked.
        assert_eq!(free.actuator[i], command[i], "joint {i}");
    }
    // The plant reports the clamped torque it held over a period.
    let mut plant = panda_plant(settings);
    plant.set_state(&THETA, &DTHETA).unwrap();
    plant.apply(ColRef::from_slice(&command), 0.002).unwrap();
    for i in 0..7 {
        assert_eq!(
            plant.applied_torque()[i],
            command[i].clamp(-effort[i], effort[i])
        );
    }
}

#[test]
fn joint_limits_act_only_when_asked() {
    // Joint 4 at 0 rad, above its upper limit −0.0698 rad.
    let mut theta = THETA;
    theta[3] = 0.0;
    let mut settings = exact();
    settings.mismatch.joint_limits = true;
    let on = forward(settings.clone(), &theta, &DTHETA, &TAU);
    assert_eq!(on.active_limits, 1);
    assert!(on.constraint[3] < 0.0, "the limit pushes joint 4 back down");
    for i in (0..7).filter(|&i| i != 3) {
        assert_eq!(on.constraint[i], 0.0, "joint {i}");
    }
    let off = forward(exact(), &theta, &DTHETA, &TAU);
    assert_eq!(off.active_limits, 0);
    assert_eq!(off.constraint.norm_l2(), 0.0);
    // Inside the limits nothing acts even when they are on.
    let inside = forward(settings, &THETA, &DTHETA, &TAU);
    assert_eq!(inside.active_limits, 0);
    assert_eq!(inside.constraint, exact_forward().constraint);
}
