//! The report's "Departures from the printed paper" (ERRATA.md): what every
//! run of the controller does differently from the printed equations, and
//! what this scenario chooses that the paper does not.

use crate::file::{
    InitialEstimate, IntegratorKind, PlantKind, RobotKind, Subtask, TrajectoryKind, UpdateLaw,
};
use crate::resolve::Resolved;
use std::fmt::Write as _;

impl Resolved {
    /// The departures of this run from the printed paper, one
    /// `(what, printed, here, why)` row each: the corrections every run
    /// makes (ERRATA E2, E3, E4, E6; E1 on the paper's arm) and the choices
    /// of the scenario the paper does not make or leaves open (E7, the
    /// sub-task's form, the update law, the plant).
    #[must_use]
    pub fn departures(&self) -> Vec<[String; 4]> {
        let s = &self.scenario;
        let c = &s.controller;
        let estimator = c.estimator.clone().unwrap_or_default();
        let alpha = c.alpha.unwrap_or_default();
        let row = |a: &str, b: &str, c: &str, d: &str| {
            [a.to_owned(), b.to_owned(), c.to_owned(), d.to_owned()]
        };
        let mut rows = Vec::new();
        if s.robot.kind == RobotKind::Paper {
            rows.push(row(
                "inertia matrix, eq. (68) (ERRATA E1)",
                "m13 = φ2 + φ5c23 + φ6c3, m23 = φ2 + φ6c3",
                "m13 = φ3 + φ5c23 + φ6c3, m23 = φ3 + φ6c3",
                "the printed M is indefinite; the corrected one is the planar arm of the printed φ",
            ));
        }
        rows.push(row(
            "filtered regressor, App. B (E2)",
            "Ẏ_f = −αY_f + Y",
            "Y_f = α(P + Y_M(θ,θ̇)), Ṗ = −α(P + Y_M) − Y_Ṁ(θ,θ̇,θ̇) + Y_N",
            &if (alpha - 1.0).abs() < f64::EPSILON {
                "the printed form satisfies eq. (31) only for α = 1, this run's α, where both agree"
                    .to_owned()
            } else {
                format!(
                    "the printed form satisfies eq. (31) only for α = 1; this run has α = {alpha}"
                )
            },
        ));
        rows.push(row(
            "φ_N, eq. (54) (E4)",
            "+ J_φ(g − θ̇ − z/α)",
            "− J_φ(g − θ̇ − z/α)",
            "only the minus sign gives eq. (55)",
        ));
        let estimate = match &c.initial_estimate {
            None => "the default estimate".to_owned(),
            Some(InitialEstimate::Fraction(f)) => format!("{f} φ"),
            Some(InitialEstimate::BodyFactors(v)) => format!("φ with body factors {v:?}"),
            Some(InitialEstimate::Values(_)) => "the values given".to_owned(),
            Some(InitialEstimate::Urdf(path)) => format!("the parameters of {}", path.display()),
        };
        rows.push(row(
            "φ̂(t0) and the projection (E3, E6, Remark 4)",
            "φ̂(t0) = 0, projection unspecified",
            &format!(
                "φ̂(t0) = {}, projected onto an admissible set keeping M̂ positive definite (margin {}, boundary layer {})",
                estimate,
                estimator.margin.unwrap_or_default(),
                estimator.boundary_layer.unwrap_or_default()
            ),
            "φ̂ = 0 makes M̂ = 0 singular; without a projection M̂ loses invertibility",
        ));
        rows.push(row(
            "x_d(t0) (E7)",
            "not given",
            "x_d(t0) = x(θ(t0))",
            if s.trajectory.kind == Some(TrajectoryKind::Paper) {
                "e(t0) = 0; the paper's ẋ_d from there"
            } else {
                "e(t0) = 0; the reference is defined from the start"
            },
        ));
        let r = &s.run;
        let integrator = match r.integrator.unwrap_or_default() {
            IntegratorKind::Dopri5 => "Dormand–Prince 5(4)",
            IntegratorKind::Dop853 => "Dormand–Prince 8(5,3)",
        };
        rows.push(row(
            "integration",
            "not given",
            &format!(
                "{integrator}, adaptive, rtol = {}, atol = {}",
                r.rtol.unwrap_or_default(),
                r.atol.unwrap_or_default()
            ),
            "",
        ));
        match c.subtask.unwrap_or_default() {
            Subtask::JointLimitsNormalized => rows.push(row(
                "sub-task β, eq. (66)",
                "β = Πᵢ (θᵢ − θᵢᵐⁱⁿ)(θᵢᵐᵃˣ − θᵢ) / (θᵢᵐⁱⁿ θᵢᵐᵃˣ)",
                "β = Πᵢ (θᵢ − θᵢᵐⁱⁿ)(θᵢᵐᵃˣ − θᵢ) / ((θᵢᵐᵃˣ − θᵢᵐⁱⁿ)/2)², 1 with every joint mid-range",
                "(66) needs both limits of a joint nonzero and of one sign; where it applies the two differ by a positive constant factor",
            )),
            Subtask::Manipulability => rows.push(row(
                "sub-task",
                "joint-limit avoidance, eq. (66), in the simulation",
                "singularity avoidance, β = det(J Jᵀ) (Remark 7)",
                "the scenario's choice",
            )),
            Subtask::None => rows.push(row(
                "sub-task",
                "eq. (66)",
                "none (β = 0: the null-space motion only decays, eq. 55)",
                "the scenario's choice",
            )),
            Subtask::JointLimits => {}
        }
        match estimator.update {
            Some(UpdateLaw::Gradient) => rows.push(row(
                "update law, eqs. (46)–(48)",
                "least squares",
                "gradient, Γ constant",
                "the scenario's choice",
            )),
            Some(UpdateLaw::LeastSquaresSquareRoot) => rows.push(row(
                "gain of the update, eq. (48)",
                "Γ integrated",
                "S integrated, Γ = SSᵀ (positive semidefinite by construction)",
                "the scenario's choice",
            )),
            _ => {}
        }
        match s.plant.kind.unwrap_or_default() {
            PlantKind::Model => {}
            PlantKind::Sampled => rows.push(row(
                "plant",
                "continuous time",
                &format!(
                    "sampled data, period {} s, torque held over each period",
                    s.plant.period.unwrap_or_default()
                ),
                "as a real robot is driven; the identities hold only to the order of the period",
            )),
            PlantKind::Mujoco => rows.push(row(
                "plant",
                "the model, continuous time",
                &format!(
                    "MuJoCo, sampled data, period {} s",
                    s.plant.period.unwrap_or_default()
                ),
                "an independent simulator with the effects the model leaves out",
            )),
        }
        rows
    }

    /// [`Resolved::departures`] as the report's section.
    pub(crate) fn departures_section(&self) -> String {
        let mut text = String::from(
            "\n## Departures from the printed paper (ERRATA.md)\n\n| what | printed | here | why |\n|---|---|---|---|\n",
        );
        for [what, printed, here, why] in self.departures() {
            let _ = writeln!(text, "| {what} | {printed} | {here} | {why} |");
        }
        text
    }
}
