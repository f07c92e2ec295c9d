//! Misuse and edge cases: constructor errors, wrong sizes, non-finite
//! entries, a bad bound `δ`, and the singular Jacobian of a stretched arm.
#![allow(non_snake_case)]

mod common;

use common::{PAPER_LENGTHS, jacobian, jacobian_rate};
use faer::{Col, Mat};
use selfmotion_kinematics::{KinematicsError, PlanarTask, PlanarTaskMap, Redundancy, TaskMap};

fn paper_arm() -> PlanarTaskMap {
    PlanarTaskMap::new(&PAPER_LENGTHS, PlanarTask::Position).unwrap()
}

#[test]
fn task_map_needs_more_joints_than_coordinates() {
    assert_eq!(
        PlanarTaskMap::new(&[0.4, 0.3], PlanarTask::Position),
        Err(KinematicsError::NotRedundant { n: 2, m: 2 })
    );
    assert_eq!(
        PlanarTaskMap::new(&PAPER_LENGTHS, PlanarTask::PositionAndOrientation),
        Err(KinematicsError::NotRedundant { n: 3, m: 3 })
    );
    assert!(PlanarTaskMap::new(&[0.4, 0.3, 0.2, 0.1], PlanarTask::PositionAndOrientation).is_ok());
}

#[test]
fn task_map_rejects_non_physical_lengths() {
    for bad in [0.0, -0.3, f64::NAN, f64::INFINITY] {
        match PlanarTaskMap::new(&[0.4, bad, 0.3], PlanarTask::Position) {
            Err(KinematicsError::InvalidLength { link: 1, value }) => {
                assert!(value == bad || (value.is_nan() && bad.is_nan()));
            }
            other => panic!("length {bad}: expected InvalidLength, got {other:?}"),
        }
    }
}

#[test]
fn task_map_rejects_bad_arguments() {
    let map = paper_arm();
    let mut ws = map.workspace();
    let mut J = Mat::zeros(2, 3);
    let short = Col::<f64>::zeros(2);
    let theta = Col::<f64>::from_fn(3, |i| 0.3 * i as f64);
    let mut nan = theta.clone();
    nan[1] = f64::NAN;
    let dimension =
        |r: Result<(), KinematicsError>| matches!(r, Err(KinematicsError::Dimension { .. }));
    assert!(dimension(map.jacobian(&mut ws, short.as_ref(), J.as_mut())));
    assert!(dimension(map.jacobian(
        &mut ws,
        theta.as_ref(),
        Mat::zeros(3, 3).as_mut()
    )));
    assert!(dimension(map.position(
        &mut ws,
        theta.as_ref(),
        Col::zeros(3).as_mut()
    )));
    assert!(dimension(map.jacobian_rate(
        &mut ws,
        theta.as_ref(),
        short.as_ref(),
        J.as_mut()
    )));
    assert!(dimension(map.jacobian_second_rate(
        &mut ws,
        theta.as_ref(),
        theta.as_ref(),
        short.as_ref(),
        J.as_mut()
    )));
    let other = PlanarTaskMap::new(&[1.0; 5], PlanarTask::Position).unwrap();
    assert!(dimension(map.jacobian(
        &mut other.workspace(),
        theta.as_ref(),
        J.as_mut()
    )));
    assert!(matches!(
        map.jacobian_rate(&mut ws, theta.as_ref(), nan.as_ref(), J.as_mut()),
        Err(KinematicsError::NonFinite {
            what: "dtheta",
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        map.jacobian(&mut ws, nan.as_ref(), J.as_mut()),
        Err(KinematicsError::NonFinite {
            what: "theta",
            index: 1,
            ..
        })
    ));
}

#[test]
fn redundancy_needs_a_redundant_task() {
    assert_eq!(
        Redundancy::new(3, 3).err(),
        Some(KinematicsError::NotRedundant { n: 3, m: 3 })
    );
    assert_eq!(
        Redundancy::new(2, 3).err(),
        Some(KinematicsError::NotRedundant { n: 2, m: 3 })
    );
    assert_eq!(
        Redundancy::new(3, 0).err(),
        Some(KinematicsError::EmptyTask)
    );
}

#[test]
fn redundancy_rejects_bad_arguments() {
    let map = paper_arm();
    let theta = Col::from_fn(3, |i| 0.5 + 0.4 * i as f64);
    let (J, Jdot) = (
        jacobian(&map, &theta),
        jacobian_rate(&map, &theta, &Col::from_fn(3, |_| 0.2)),
    );
    let mut r = Redundancy::new(3, 2).unwrap();
    for delta in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        match r.update(J.as_ref(), Jdot.as_ref(), delta) {
            Err(KinematicsError::InvalidBound(d)) => {
                assert!(d == delta || (d.is_nan() && delta.is_nan()))
            }
            other => panic!("delta {delta}: expected InvalidBound, got {other:?}"),
        }
    }
    assert!(matches!(
        r.update(Mat::zeros(2, 4).as_ref(), Jdot.as_ref(), 1e-3),
        Err(KinematicsError::Dimension { what: "J", .. })
    ));
    assert!(matches!(
        r.update(J.as_ref(), Mat::zeros(3, 3).as_ref(), 1e-3),
        Err(KinematicsError::Dimension { what: "Jdot", .. })
    ));
    let mut bad = Jdot.clone();
    bad[(1, 2)] = f64::NAN;
    assert!(matches!(
        r.update(J.as_ref(), bad.as_ref(), 1e-3),
        Err(KinematicsError::NonFinite {
            what: "Jdot",
            index: 5,
            ..
        })
    ));
}

/// The stretched paper arm (θ = 0) has rank-1 `J`: `update` refuses it with
/// `Singular` naming `σ_min ≈ 0` and `δ`, and keeps its previous results.
#[test]
fn stretched_arm_is_singular() {
    let map = paper_arm();
    let mut r = Redundancy::new(3, 2).unwrap();
    let good = Col::from_fn(3, |i| 0.5 + 0.4 * i as f64);
    let rate = Col::from_fn(3, |_| 0.2);
    r.update(
        jacobian(&map, &good).as_ref(),
        jacobian_rate(&map, &good, &rate).as_ref(),
        1e-3,
    )
    .unwrap();
    let before = r.pseudo_inverse().to_owned();
    let stretched = Col::<f64>::zeros(3);
    let delta = 1e-3;
    let err = r
        .update(
            jacobian(&map, &stretched).as_ref(),
            jacobian_rate(&map, &stretched, &rate).as_ref(),
            delta,
        )
        .unwrap_err();
    match err {
        KinematicsError::Singular {
            sigma_min,
            delta: d,
        } => {
            assert!(sigma_min < 1e-7, "sigma_min = {sigma_min}");
            assert_eq!(d, delta);
        }
        other => panic!("expected Singular, got {other:?}"),
    }
    assert!(err.to_string().contains("1e-3"), "{err}");
    assert_eq!(r.pseudo_inverse().to_owned(), before);
    assert_eq!(r.jacobian().to_owned(), jacobian(&map, &good));
}

/// Near the stretched arm `σ_min` is small but not zero: `Singular` reports
/// the true `σ_min` (faer's SVD) once `δ` exceeds it, and `update` succeeds
/// with that `σ_min` once `δ` is below it.
#[test]
fn near_singular_bound_is_sharp() {
    let map = paper_arm();
    let theta = Col::from_fn(3, |i| if i == 1 { 1e-3 } else { 0.0 });
    let J = jacobian(&map, &theta);
    let sigma = *J.singular_values().unwrap().last().unwrap();
    assert!(sigma > 1e-5 && sigma < 1e-3, "sigma = {sigma}");
    let Jdot = Mat::zeros(2, 3);
    let mut r = Redundancy::new(3, 2).unwrap();
    match r.update(J.as_ref(), Jdot.as_ref(), 1.01 * sigma) {
        Err(KinematicsError::Singular { sigma_min, .. }) => {
            assert!(
                (sigma_min - sigma).abs() <= 1e-9 * sigma,
                "{sigma_min} vs {sigma}"
            )
        }
        other => panic!("expected Singular, got {other:?}"),
    }
    r.update(J.as_ref(), Jdot.as_ref(), 0.99 * sigma).unwrap();
    assert!((r.sigma_min() - sigma).abs() <= 1e-9 * sigma);
}

/// Before any update the outputs are those of `J = [I_m 0]`, `J̇ = 0`.
#[test]
fn fresh_redundancy_holds_a_coordinate_selector() {
    let r = Redundancy::new(4, 2).unwrap();
    let selector = Mat::from_fn(2, 4, |i, j| if i == j { 1.0 } else { 0.0 });
    assert_eq!(r.jacobian().to_owned(), selector);
    assert_eq!(
        r.pseudo_inverse().to_owned(),
        selector.transpose().to_owned()
    );
    let projector = Mat::from_fn(4, 4, |i, j| if i == j && i >= 2 { 1.0 } else { 0.0 });
    assert_eq!(r.null_space_projector().to_owned(), projector);
    assert_eq!(r.j_phi().to_owned(), Mat::zeros(4, 4));
    assert_eq!(r.sigma_min(), 1.0);
}

/// `update_projection` gives bit-for-bit the projection outputs of `update`
/// and no rates; the rates come back with the next full `update`, and a
/// refused (singular) update in between leaves the rates' availability as it was.
#[test]
fn update_projection_skips_only_the_rates() {
    let map = paper_arm();
    let theta = Col::from_fn(3, |i| 0.5 + 0.4 * i as f64);
    let rate = Col::from_fn(3, |i| 0.2 - 0.3 * i as f64);
    let (J, Jdot) = (jacobian(&map, &theta), jacobian_rate(&map, &theta, &rate));
    let mut full = Redundancy::new(3, 2).unwrap();
    full.update(J.as_ref(), Jdot.as_ref(), 1e-3).unwrap();
    let mut partial = Redundancy::new(3, 2).unwrap();
    partial
        .update_projection(J.as_ref(), Jdot.as_ref(), 1e-3)
        .unwrap();
    assert_eq!(partial.pseudo_inverse(), full.pseudo_inverse());
    assert_eq!(partial.null_space_projector(), full.null_space_projector());
    assert_eq!(partial.j_phi(), full.j_phi());
    assert_eq!(partial.sigma_min(), full.sigma_min());
    assert!(partial.pseudo_inverse_rate().is_none());
    assert!(partial.projection_rate().is_none());

    let stretched = Col::<f64>::zeros(3);
    let singular = |r: &mut Redundancy| {
        r.update(
            jacobian(&map, &stretched).as_ref(),
            jacobian_rate(&map, &stretched, &rate).as_ref(),
            1e-3,
        )
        .is_err()
    };
    assert!(singular(&mut partial));
    assert!(partial.pseudo_inverse_rate().is_none());
    assert!(singular(&mut full));
    assert!(full.pseudo_inverse_rate().is_some());

    partial.update(J.as_ref(), Jdot.as_ref(), 1e-3).unwrap();
    assert_eq!(partial.pseudo_inverse_rate(), full.pseudo_inverse_rate());
    assert_eq!(partial.projection_rate(), full.projection_rate());
}

#[test]
fn task_map_from_a_model_has_its_lengths_and_checks_others() {
    use selfmotion_model::{PlanarArm, PlanarLink, Plane};
    let links: Vec<_> = [0.5, 0.4, 0.3, 0.2]
        .iter()
        .map(|&length| PlanarLink {
            length,
            mass: 1.0,
            com: 0.5 * length,
            inertia: 0.01,
            friction: 0.0,
        })
        .collect();
    let arm = PlanarArm::new(&links, Plane::Horizontal).unwrap();
    let map = PlanarTaskMap::from_arm(&arm, PlanarTask::PositionAndOrientation).unwrap();
    assert_eq!(map.lengths(), arm.lengths());
    assert_eq!(map.check_lengths(arm.lengths()), Ok(()));
    // One ulp off in link 2 is a different arm.
    let mut typo = arm.lengths().to_vec();
    typo[2] = f64::from_bits(typo[2].to_bits() + 1);
    assert_eq!(
        map.check_lengths(&typo),
        Err(KinematicsError::LengthMismatch {
            link: 2,
            map: 0.3,
            model: typo[2],
        })
    );
    assert!(matches!(
        map.check_lengths(&PAPER_LENGTHS),
        Err(KinematicsError::Dimension {
            what: "model lengths",
            expected_rows: 4,
            rows: 3,
            ..
        })
    ));
    // Three joints are not redundant for a 3-coordinate task.
    let three = PlanarArm::new(&links[..3], Plane::Horizontal).unwrap();
    assert_eq!(
        PlanarTaskMap::from_arm(&three, PlanarTask::PositionAndOrientation),
        Err(KinematicsError::NotRedundant { n: 3, m: 3 })
    );
}

/// A user's task map that implements only what every task map must: the
/// second rate of its Jacobian comes from the trait's default.
struct Line;

impl TaskMap for Line {
    type Workspace = ();
    fn dof(&self) -> usize {
        2
    }
    fn task_dim(&self) -> usize {
        1
    }
    fn workspace(&self) {}
    fn position(
        &self,
        _: &mut (),
        theta: faer::ColRef<'_, f64>,
        mut out: faer::ColMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        selfmotion_linalg::check::check_col("theta", theta, 2)?;
        out[0] = theta[0] + theta[1];
        Ok(())
    }
    fn jacobian(
        &self,
        _: &mut (),
        theta: faer::ColRef<'_, f64>,
        mut out: faer::MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        selfmotion_linalg::check::check_col("theta", theta, 2)?;
        out.fill(1.0);
        Ok(())
    }
    fn jacobian_rate(
        &self,
        _: &mut (),
        _: faer::ColRef<'_, f64>,
        _: faer::ColRef<'_, f64>,
        mut out: faer::MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        out.fill(0.0);
        Ok(())
    }
}

#[test]
fn a_user_task_map_needs_no_second_rate_and_reports_its_checks() {
    let theta = Col::<f64>::zeros(2);
    let mut out = Mat::<f64>::zeros(1, 2);
    assert_eq!(
        Line.jacobian_second_rate(
            &mut (),
            theta.as_ref(),
            theta.as_ref(),
            theta.as_ref(),
            out.as_mut()
        ),
        Err(KinematicsError::NotProvided {
            what: "jacobian_second_rate"
        })
    );
    let mut x = Col::<f64>::zeros(1);
    assert!(matches!(
        Line.position(&mut (), Col::<f64>::zeros(3).as_ref(), x.as_mut()),
        Err(KinematicsError::Dimension {
            what: "theta",
            expected_rows: 2,
            rows: 3,
            ..
        })
    ));
}
