//! Joint-limit avoidance, the sub-task of the paper's simulation, eq. (66).
//!
//! `β(θ) = Πᵢ fᵢ(θᵢ)` with `fᵢ = (1 − θᵢ/θᵢᵐᵃˣ)(θᵢ/θᵢᵐⁱⁿ − 1)
//! = −(θᵢ − θᵢᵐⁱⁿ)(θᵢ − θᵢᵐᵃˣ) / (θᵢᵐⁱⁿ θᵢᵐᵃˣ)`.
//!
//! ## Which limits (66) accepts
//! The paper takes `θᵢᵐⁱⁿ, θᵢᵐᵃˣ ∈ ℝ⁺`. Each factor is a downward parabola
//! with roots at both limits divided by `θᵢᵐⁱⁿ θᵢᵐᵃˣ`; it is positive exactly
//! inside the limits if and only if `θᵢᵐⁱⁿ θᵢᵐᵃˣ > 0`, that is both limits have
//! the same sign (both positive as in the paper, or both negative). A zero
//! limit divides by zero, and limits on either side of 0 flip the sign (the
//! factor is then positive *outside* the limits): both are rejected with
//! [`ControlError::InvalidJointLimits`] by [`JointLimits::new`].
//!
//! ## Limits of any sign: [`JointLimits::normalized`] (a departure)
//! Real arms have limits on both sides of zero (the Panda's joint 1 spans
//! ±2.9 rad). [`JointLimits::normalized`] divides each factor by
//! `((θᵢᵐᵃˣ − θᵢᵐⁱⁿ)/2)²` instead of `θᵢᵐⁱⁿθᵢᵐᵃˣ`:
//! `fᵢ = (θᵢ − θᵢᵐⁱⁿ)(θᵢᵐᵃˣ − θᵢ) / ((θᵢᵐᵃˣ − θᵢᵐⁱⁿ)/2)²`, which is 1 at the
//! middle of the range, positive exactly inside it and zero on a limit, for
//! limits of any sign. Where (66) applies the two differ by the positive
//! constant `Πᵢ θᵢᵐⁱⁿθᵢᵐᵃˣ / ((θᵢᵐᵃˣ − θᵢᵐⁱⁿ)/2)²`, so they have the same
//! zero set, sign and gradient direction; `k_y` and `k_s` act on a rescaled β.
//!
//! ## β > 0 does not prove the limits hold (ERRATA E7)
//! β is a product: two joints past a limit make two negative factors and β
//! positive again. [`JointLimits::within`] and [`JointLimits::margins`] check
//! every joint against its own limits; use them, not β, to judge the sub-task.

use crate::ControlError;
use crate::sub_task::{SubTask, SubTaskEval};
use faer::{ColMut, ColRef};
use selfmotion_linalg::check::{check_col, check_shape};
use selfmotion_model::ModelError;

/// Joint-limit sub-task of eq. (66): `β = Πᵢ (1 − θᵢ/θᵢᵐᵃˣ)(θᵢ/θᵢᵐⁱⁿ − 1)`,
/// positive strictly inside all limits, zero on a limit; limits in rad. Or its
/// normalized form for limits of any sign, [`JointLimits::normalized`].
///
/// Eq. (66) needs both limits of a joint to have the same sign (the paper
/// takes them positive): each factor divides by `θᵢᵐⁱⁿθᵢᵐᵃˣ`, and limits on
/// either side of zero would make it positive *outside* them. β > 0 does not
/// prove the limits hold (ERRATA E7): two joints past a limit make it positive
/// again; [`JointLimits::within`] and [`JointLimits::margins`] check every joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimits {
    min: Vec<f64>,
    max: Vec<f64>,
    /// The divisor of each factor: `θᵢᵐⁱⁿθᵢᵐᵃˣ` (eq. 66) or `((θᵢᵐᵃˣ − θᵢᵐⁱⁿ)/2)²`.
    scale: Vec<f64>,
}

/// Scratch memory of [`JointLimits::evaluate`](SubTask::evaluate): the factors
/// fᵢ, their slopes fᵢ' and the prefix/suffix products of the fᵢ.
#[derive(Debug, Clone)]
pub struct JointLimitsWorkspace {
    factor: Vec<f64>,
    slope: Vec<f64>,
    prefix: Vec<f64>,
    suffix: Vec<f64>,
}

impl JointLimits {
    /// Builds the sub-task from per-joint limits `min`, `max` (rad, n each).
    ///
    /// # Errors
    /// [`ModelError::Dimension`] if the lengths differ or are 0;
    /// [`ModelError::NonFinite`] for a non-finite limit;
    /// [`ControlError::InvalidJointLimits`] if `min ≥ max`, a limit is zero, or
    /// the limits lie on either side of zero (see the module docs).
    pub fn new(min: &[f64], max: &[f64]) -> Result<Self, ControlError> {
        check_limits(min, max)?;
        for (joint, (&lo, &hi)) in min.iter().zip(max).enumerate() {
            let reject = |rule| {
                Err(ControlError::InvalidJointLimits {
                    joint,
                    min: lo,
                    max: hi,
                    rule,
                })
            };
            if lo == 0.0 || hi == 0.0 {
                return reject("eq. (66) divides by each limit, so a limit must not be 0");
            }
            if lo * hi < 0.0 {
                return reject(
                    "eq. (66) needs both limits of the same sign (the paper takes them > 0); use JointLimits::normalized",
                );
            }
        }
        Ok(Self {
            min: min.to_vec(),
            max: max.to_vec(),
            scale: min.iter().zip(max).map(|(lo, hi)| lo * hi).collect(),
        })
    }

    /// The normalized joint-limit sub-task for limits of any sign, a departure
    /// from eq. (66) for real arms (the Panda's joint 1 spans ±2.9 rad):
    /// `β = Πᵢ (θᵢ − θᵢᵐⁱⁿ)(θᵢᵐᵃˣ − θᵢ) / ((θᵢᵐᵃˣ − θᵢᵐⁱⁿ)/2)²`, 1 with every
    /// joint mid-range, positive exactly inside all limits and zero on one.
    /// Where (66) applies the two differ by the positive constant
    /// `Πᵢ θᵢᵐⁱⁿθᵢᵐᵃˣ / ((θᵢᵐᵃˣ − θᵢᵐⁱⁿ)/2)²`: the same zero set, sign and
    /// gradient direction, with `k_y` and `k_s` acting on a rescaled β.
    ///
    /// # Errors
    /// [`ModelError::Dimension`] if the lengths differ or are 0;
    /// [`ModelError::NonFinite`] for a non-finite limit;
    /// [`ControlError::InvalidJointLimits`] if `min ≥ max`.
    pub fn normalized(min: &[f64], max: &[f64]) -> Result<Self, ControlError> {
        check_limits(min, max)?;
        Ok(Self {
            min: min.to_vec(),
            max: max.to_vec(),
            scale: min
                .iter()
                .zip(max)
                .map(|(lo, hi)| (0.5 * (hi - lo)).powi(2))
                .collect(),
        })
    }

    /// The lower limits θᵢᵐⁱⁿ (rad).
    #[must_use]
    pub fn min(&self) -> &[f64] {
        &self.min
    }

    /// The upper limits θᵢᵐᵃˣ (rad).
    #[must_use]
    pub fn max(&self) -> &[f64] {
        &self.max
    }

    /// Writes each joint's signed distance to its nearer limit,
    /// `min(θᵢ − θᵢᵐⁱⁿ, θᵢᵐᵃˣ − θᵢ)` (rad, n): > 0 strictly inside, 0 on a
    /// limit, < 0 past one. Unlike β (ERRATA E7) it judges every joint.
    ///
    /// # Errors
    /// Wrong sizes or non-finite θ.
    pub fn margins(
        &self,
        theta: ColRef<'_, f64>,
        mut out: ColMut<'_, f64>,
    ) -> Result<(), ControlError> {
        let n = self.min.len();
        check_col("theta", theta, n)?;
        check_shape("margins output", out.nrows(), 1, n, 1)?;
        for i in 0..n {
            out[i] = (theta[i] - self.min[i]).min(self.max[i] - theta[i]);
        }
        Ok(())
    }

    /// Whether every joint is within its limits, `θᵢᵐⁱⁿ ≤ θᵢ ≤ θᵢᵐᵃˣ` (limits
    /// included). Checks each joint directly: β > 0 does not imply it (ERRATA E7).
    ///
    /// # Errors
    /// Wrong sizes or non-finite θ.
    pub fn within(&self, theta: ColRef<'_, f64>) -> Result<bool, ControlError> {
        check_col("theta", theta, self.min.len())?;
        Ok((0..self.min.len()).all(|i| self.min[i] <= theta[i] && theta[i] <= self.max[i]))
    }
}

impl SubTask for JointLimits {
    type Workspace = JointLimitsWorkspace;

    fn dof(&self) -> usize {
        self.min.len()
    }

    fn workspace(&self) -> JointLimitsWorkspace {
        let n = self.min.len();
        JointLimitsWorkspace {
            factor: vec![0.0; n],
            slope: vec![0.0; n],
            prefix: vec![0.0; n + 1],
            suffix: vec![0.0; n + 1],
        }
    }

    /// β of eq. (66) (or its normalized form) with its exact gradient and
    /// Hessian, O(n²), no division by a factor (so exact on a limit, where a
    /// factor is 0). With `fᵢ = −(θᵢ − θᵢᵐⁱⁿ)(θᵢ − θᵢᵐᵃˣ)/sᵢ`,
    /// `fᵢ' = −(2θᵢ − θᵢᵐⁱⁿ − θᵢᵐᵃˣ)/sᵢ` and `fᵢ'' = −2/sᵢ` (sᵢ = θᵢᵐⁱⁿθᵢᵐᵃˣ for
    /// (66), ((θᵢᵐᵃˣ − θᵢᵐⁱⁿ)/2)² normalized):
    /// `∂β/∂θᵢ = fᵢ' Π_{k≠i} f_k`, `∂²β/∂θᵢ² = fᵢ'' Π_{k≠i} f_k`,
    /// `∂²β/∂θᵢ∂θⱼ = fᵢ' fⱼ' Π_{k≠i,j} f_k` (i ≠ j).
    fn evaluate(
        &self,
        ws: &mut JointLimitsWorkspace,
        theta: ColRef<'_, f64>,
        out: &mut SubTaskEval,
    ) -> Result<(), ControlError> {
        let n = self.min.len();
        check_col("theta", theta, n)?;
        out.check_dof(n)?;
        check_shape("joint-limits workspace", ws.factor.len(), 1, n, 1)?;
        for i in 0..n {
            let (lo, hi, t) = (self.min[i], self.max[i], theta[i]);
            let scale = self.scale[i];
            ws.factor[i] = -(t - lo) * (t - hi) / scale;
            ws.slope[i] = -(2.0 * t - lo - hi) / scale;
        }
        // prefix[i] = Π_{k<i} f_k, suffix[i] = Π_{k≥i} f_k.
        ws.prefix[0] = 1.0;
        ws.suffix[n] = 1.0;
        for i in 0..n {
            ws.prefix[i + 1] = ws.prefix[i] * ws.factor[i];
            ws.suffix[n - 1 - i] = ws.suffix[n - i] * ws.factor[n - 1 - i];
        }
        out.beta = ws.prefix[n];
        for i in 0..n {
            let others = ws.prefix[i] * ws.suffix[i + 1];
            out.gradient[i] = ws.slope[i] * others;
            out.hessian[(i, i)] = -2.0 / self.scale[i] * others;
            // Π_{k≠i,j} f_k = prefix[i] · (Π_{i<k<j} f_k) · suffix[j+1], j > i.
            let mut between = 1.0;
            for j in i + 1..n {
                let h = ws.slope[i] * ws.slope[j] * ws.prefix[i] * between * ws.suffix[j + 1];
                out.hessian[(i, j)] = h;
                out.hessian[(j, i)] = h;
                between *= ws.factor[j];
            }
        }
        Ok(())
    }
}

/// Lengths, finiteness and `min < max` for every joint.
fn check_limits(min: &[f64], max: &[f64]) -> Result<(), ControlError> {
    if min.is_empty() {
        return Err(ModelError::Dimension {
            what: "joint limits min",
            expected_rows: 1,
            expected_cols: 1,
            rows: 0,
            cols: 1,
        }
        .into());
    }
    check_shape("joint limits max", max.len(), 1, min.len(), 1)?;
    check_col("joint limits min", ColRef::from_slice(min), min.len())?;
    check_col("joint limits max", ColRef::from_slice(max), max.len())?;
    for (joint, (&lo, &hi)) in min.iter().zip(max).enumerate() {
        if lo >= hi {
            return Err(ControlError::InvalidJointLimits {
                joint,
                min: lo,
                max: hi,
                rule: "min must be < max",
            });
        }
    }
    Ok(())
}
