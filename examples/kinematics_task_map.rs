//! The kinematics layer alone: a user-defined task map, `J⁺`, the
//! null-space projector and `d/dt J⁺`.
//!
//! A 3-joint planar arm whose task is the height of its tip and the angle of
//! its last link (m = 2, so one redundant degree of freedom), written as a
//! user's own [`TaskMap`]: argument checks from `selfmotion_linalg::check`
//! with `?` into [`KinematicsError`], no `jacobian_second_rate` (the trait's
//! default says it is not provided). [`Redundancy`] then gives the right
//! pseudo-inverse `J⁺ = Jᵀ(JJᵀ)⁻¹` (eq. 5), the projector `I − J⁺J`
//! (eq. 10) and `d/dt J⁺` (eq. 12), checked here against `J J⁺ = I`, `J(I −
//! J⁺J) = 0` and a central finite difference of `J⁺` along `θ̇`. Uses only
//! `selfmotion-kinematics` and the crates below it.
//!
//! Run with `cargo run --example kinematics_task_map`.
#![allow(non_snake_case)]

use selfmotion_kinematics::faer::{Col, ColMut, ColRef, Mat, MatMut, Scale};
use selfmotion_kinematics::{KinematicsError, Redundancy, TaskMap};
use selfmotion_linalg::check::{check_col, check_shape};

/// Tip height and last-link angle of a planar arm with links `l` (m).
struct HeightAndAngle {
    l: [f64; 3],
}

impl HeightAndAngle {
    /// Cumulative angles `α_k = θ_1 + … + θ_k`.
    fn angles(theta: ColRef<'_, f64>) -> [f64; 3] {
        [
            theta[0],
            theta[0] + theta[1],
            theta[0] + theta[1] + theta[2],
        ]
    }
}

impl TaskMap for HeightAndAngle {
    type Workspace = ();
    fn dof(&self) -> usize {
        3
    }
    fn task_dim(&self) -> usize {
        2
    }
    fn workspace(&self) {}

    fn position(
        &self,
        _: &mut (),
        theta: ColRef<'_, f64>,
        mut out: ColMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        check_col("theta", theta, 3)?;
        check_shape("x output", out.nrows(), 1, 2, 1)?;
        let a = Self::angles(theta);
        out[0] = (0..3).map(|k| self.l[k] * a[k].sin()).sum();
        out[1] = a[2];
        Ok(())
    }

    fn jacobian(
        &self,
        _: &mut (),
        theta: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        check_col("theta", theta, 3)?;
        check_shape("J output", out.nrows(), out.ncols(), 2, 3)?;
        let a = Self::angles(theta);
        for j in 0..3 {
            // Joint j moves links k ≥ j.
            out[(0, j)] = (j..3).map(|k| self.l[k] * a[k].cos()).sum();
            out[(1, j)] = 1.0;
        }
        Ok(())
    }

    fn jacobian_rate(
        &self,
        _: &mut (),
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        check_col("theta", theta, 3)?;
        check_col("dtheta", dtheta, 3)?;
        check_shape("Jdot output", out.nrows(), out.ncols(), 2, 3)?;
        let a = Self::angles(theta);
        let da = Self::angles(dtheta);
        for j in 0..3 {
            out[(0, j)] = (j..3).map(|k| -self.l[k] * a[k].sin() * da[k]).sum();
            out[(1, j)] = 0.0;
        }
        Ok(())
    }
}

/// `J⁺` of `map` at `theta` (a fresh [`Redundancy`], δ = 1e-6).
fn pseudo_inverse(
    map: &HeightAndAngle,
    theta: ColRef<'_, f64>,
) -> Result<Mat<f64>, KinematicsError> {
    let (mut J, Jdot) = (Mat::zeros(2, 3), Mat::<f64>::zeros(2, 3));
    map.jacobian(&mut (), theta, J.as_mut())?;
    let mut r = Redundancy::new(3, 2)?;
    r.update(J.as_ref(), Jdot.as_ref(), 1e-6)?;
    Ok(r.pseudo_inverse().to_owned())
}

fn main() -> Result<(), KinematicsError> {
    let map = HeightAndAngle {
        l: [0.4, 0.36, 0.32],
    };
    let theta = Col::from_fn(3, |i| [0.5, 0.5, 3.3][i]); // rad
    let dtheta = Col::from_fn(3, |i| [0.1, -0.2, 0.3][i]); // rad/s

    let (mut J, mut Jdot) = (Mat::zeros(2, 3), Mat::zeros(2, 3));
    map.jacobian(&mut (), theta.as_ref(), J.as_mut())?;
    map.jacobian_rate(&mut (), theta.as_ref(), dtheta.as_ref(), Jdot.as_mut())?;
    let mut r = Redundancy::new(3, 2)?;
    r.update(J.as_ref(), Jdot.as_ref(), 1e-3)?;

    let pinv = r.pseudo_inverse();
    let identity_gap = (&J * pinv - Mat::<f64>::identity(2, 2)).norm_max();
    let null_gap = (&J * r.null_space_projector()).norm_max();
    println!("sigma_min(J) = {:.4}", r.sigma_min());
    println!("max |J J+ - I|     = {identity_gap:.1e}");
    println!("max |J (I - J+ J)| = {null_gap:.1e}");

    // d/dt J⁺ against (J⁺(θ + hθ̇) − J⁺(θ − hθ̇)) / 2h.
    let h = 1e-6;
    let ahead = Col::from_fn(3, |i| theta[i] + h * dtheta[i]);
    let behind = Col::from_fn(3, |i| theta[i] - h * dtheta[i]);
    let difference = (pseudo_inverse(&map, ahead.as_ref())?
        - pseudo_inverse(&map, behind.as_ref())?)
        * Scale(0.5 / h);
    let rate = r.pseudo_inverse_rate().expect("update computes the rates");
    let rate_gap = (&difference - rate).norm_max();
    println!("max |d/dt J+ - finite difference| = {rate_gap:.1e}");

    let mut out = Mat::zeros(2, 3);
    let second = map.jacobian_second_rate(
        &mut (),
        theta.as_ref(),
        dtheta.as_ref(),
        dtheta.as_ref(),
        out.as_mut(),
    );
    println!("jacobian_second_rate: {}", second.unwrap_err());

    assert!(identity_gap < 1e-12 && null_gap < 1e-12 && rate_gap < 1e-6);
    Ok(())
}
