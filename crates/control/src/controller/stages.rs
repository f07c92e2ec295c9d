//! The stages of one controller step, in order: kinematics, estimation, task
//! space, sub-task and null space, torque.
//!
//! Each stage reads what the earlier ones left in the pending diagnostics and
//! the step's buffers and writes its own signals there. The inputs were
//! checked once at the step's boundary, the gains at construction, so the
//! stages call the laws' kernels without re-checking either. What a stage
//! computes is checked once for finiteness, in stage order, after the null
//! space ([`Diagnostics::check_finite`](super::Diagnostics)), with three
//! checks where a non-finite value would otherwise surface as another
//! layer's error or be hidden: `φ̂̇` before the model evaluates `M(θ; φ̂̇)`,
//! the sub-task's `β`, `y_a`, `g`, `ġ`, and `τ` before it is clamped.

use super::{Controller, Reference};
use crate::finite_signal::finite;
use crate::null_space::kernels as null_space;
use crate::task_space::kernels as task_space;
use crate::{ControlError, SubTask};
use faer::ColRef;
use selfmotion_kinematics::TaskMap;
use selfmotion_linalg::dense::gemv;
use selfmotion_model::Dynamics;

impl<D: Dynamics, T: TaskMap, S: SubTask> Controller<D, T, S> {
    /// Kinematics, eqs. (4)–(16): `x`, `J`, `J̇` from the task map; `J⁺`,
    /// `I − J⁺J`, `J_φ` and `σ_min(J)` (Remark 2: an error below δ).
    pub(super) fn kinematics_stage(
        &mut self,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
    ) -> Result<(), ControlError> {
        let (b, d) = (&mut self.buffers, &mut self.pending);
        self.task.position(&mut self.task_ws, theta, d.x.as_mut())?;
        self.task
            .jacobian(&mut self.task_ws, theta, b.jacobian.as_mut())?;
        self.task
            .jacobian_rate(&mut self.task_ws, theta, dtheta, b.jacobian_rate.as_mut())?;
        // Checks J and J̇ (the task map's output) for finiteness.
        self.redundancy.update_projection(
            b.jacobian.as_ref(),
            b.jacobian_rate.as_ref(),
            self.gains.delta(),
        )?;
        d.sigma_min = self.redundancy.sigma_min();
        Ok(())
    }

    /// Estimation, eqs. (31)–(48): `Y_f`, `M̂`, `z` (33), the projected `φ̂̇`
    /// (46), then `(d/dt M̂) z` from the estimator.
    pub(super) fn estimation_stage(
        &mut self,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        state: &[f64],
    ) -> Result<(), ControlError> {
        self.estimator
            .evaluate(&self.model, &mut self.model_ws, theta, dtheta, state)?;
        let (est, d) = (&self.estimator, &mut self.pending);
        d.z.copy_from(est.prediction_error());
        d.constraint = est.constraint();
        d.projection_weight = est.projection_weight();
        // Checked here: the model would refuse a non-finite φ̂̇ as its argument.
        finite("phi_hat_rate", est.parameter_rate())?;
        let out = self.buffers.mhat_rate_z.as_mut();
        self.estimator
            .inertia_rate_z(&self.model, &mut self.model_ws, out)?;
        Ok(())
    }

    /// Task space, section 4: `e`, `ė` (17), `r` (37), `y` (41), `u_aux` (43),
    /// `u1` (27) and `u2` (35).
    pub(super) fn task_space_stage(
        &mut self,
        dtheta: ColRef<'_, f64>,
        reference: Reference<'_>,
    ) -> Result<(), ControlError> {
        let (b, d, g) = (&mut self.buffers, &mut self.pending, &self.gains);
        let (jac, jac_rate) = (b.jacobian.as_ref(), b.jacobian_rate.as_ref());
        task_space::tracking_errors(
            reference.position,
            reference.velocity,
            d.x.as_ref(),
            jac,
            dtheta,
            d.e.as_mut(),
            d.de.as_mut(),
        )?;
        task_space::filtered_error(d.e.as_ref(), d.de.as_ref(), g, d.r.as_mut());
        task_space::auxiliary_error(d.r.as_ref(), jac, d.z.as_ref(), g, d.y.as_mut())?;
        task_space::auxiliary_input(jac, jac_rate, d.z.as_ref(), g, b.u_aux.as_mut())?;
        task_space::task_input(
            reference.acceleration,
            d.e.as_ref(),
            d.de.as_ref(),
            jac_rate,
            dtheta,
            b.u_aux.as_ref(),
            g,
            b.u1.as_mut(),
        )?;
        let est = &self.estimator;
        task_space::estimation_input(
            est.filtered_regressor(),
            est.parameter_rate(),
            b.mhat_rate_z.as_ref(),
            g,
            b.u2.as_mut(),
        )
    }

    /// Sub-task and null space, sections 5–6: `β`, `y_a`, `g`, `ġ` (56)–(60),
    /// `ė_N` (49), `p` (52), `φ_N` (54, ERRATA E4).
    pub(super) fn null_space_stage(
        &mut self,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
    ) -> Result<(), ControlError> {
        self.sub_task
            .evaluate(&mut self.sub_task_ws, theta, &mut self.sub_task_eval)?;
        let g = &self.gains;
        self.signals
            .update(g.k_y(), g.k_s(), &self.sub_task_eval, dtheta)?;
        let (b, d, sig) = (&mut self.buffers, &mut self.pending, &self.signals);
        d.beta = self.sub_task_eval.beta;
        d.y_a = sig.y_a();
        for i in 0..b.g_minus_dtheta.nrows() {
            b.g_minus_dtheta[i] = sig.g()[i] - dtheta[i];
        }
        let projector = self.redundancy.null_space_projector();
        null_space::null_space_error(projector, b.g_minus_dtheta.as_ref(), d.de_n.as_mut())?;
        null_space::null_space_auxiliary_error(
            d.de_n.as_ref(),
            projector,
            d.z.as_ref(),
            g,
            d.p.as_mut(),
        )?;
        null_space::null_space_input(
            projector,
            self.redundancy.j_phi(),
            sig.g_rate(),
            d.p.as_ref(),
            d.z.as_ref(),
            b.g_minus_dtheta.as_ref(),
            g,
            b.work.as_mut(),
            d.phi_n.as_mut(),
        )
    }

    /// Torque, eq. (26): `τ = M̂ (J⁺u1 + φ_N) + Y_N φ̂ + u2`, checked finite
    /// and then clamped to the torque limits if there are any; and the
    /// diagnostic `λ_min(M̂)`, without the rest of the spectrum.
    pub(super) fn torque_stage(&mut self, state: &[f64]) -> Result<(), ControlError> {
        let (b, d, est) = (&mut self.buffers, &mut self.pending, &self.estimator);
        let phi_hat = ColRef::from_slice(&state[est.layout().parameters()]);
        b.acceleration.copy_from(&d.phi_n);
        gemv(
            b.acceleration.as_mut(),
            1.0,
            self.redundancy.pseudo_inverse(),
            b.u1.as_ref(),
            1.0,
        )?;
        b.tau.copy_from(&b.u2);
        gemv(
            b.tau.as_mut(),
            1.0,
            est.estimated_inertia(),
            b.acceleration.as_ref(),
            1.0,
        )?;
        gemv(b.tau.as_mut(), 1.0, est.nonlinear_regressor(), phi_hat, 1.0)?;
        finite("torque", b.tau.as_ref())?;
        if let Some(limits) = &self.torque_limits {
            for (tau, &limit) in b.tau.iter_mut().zip(limits) {
                *tau = tau.clamp(-limit, limit);
            }
        }
        d.mhat_min_eig = b.eigen.compute(est.estimated_inertia())?;
        Ok(())
    }
}
