//! The paper's printed model (eq. 68, E1 corrected) and the general planar
//! arm, derived independently, agree on the same robot.
#![allow(non_snake_case)]

mod common;

use common::*;
use faer::Col;
use proptest::prelude::*;
use selfmotion_model::{Dynamics, PaperArm};

const TOL: f64 = 1e-12;

proptest! {
    #[test]
    fn paper_preset_equals_general_arm([th, dth, ddth, v] in state(3)) {
        let planar = PaperArm.to_planar_arm();
        let phi_planar = planar.parameters();
        let phi_paper = PaperArm::parameters_from_links(&PaperArm::links());
        let mut a = Eval::new(PaperArm);
        let mut b = Eval::new(planar);
        let (th, dth, ddth, v) = (th.as_ref(), dth.as_ref(), ddth.as_ref(), v.as_ref());

        let y_paper: Col<f64> = (a.y_m(th, ddth) + a.y_n(th, dth)) * &phi_paper;
        let y_planar: Col<f64> = (b.y_m(th, ddth) + b.y_n(th, dth)) * &phi_planar;
        assert_close_col(y_paper.as_ref(), y_planar.as_ref(), TOL, "Y phi");
        assert_close(a.m(th, phi_paper.as_ref()).as_ref(), b.m(th, phi_planar.as_ref()).as_ref(), TOL, "M");
        assert_close_col(a.nl(th, dth, phi_paper.as_ref()).as_ref(), b.nl(th, dth, phi_planar.as_ref()).as_ref(), TOL, "N");
        assert_close(a.mdot(th, dth, phi_paper.as_ref()).as_ref(), b.mdot(th, dth, phi_planar.as_ref()).as_ref(), TOL, "Mdot");
        let ymd_paper: Col<f64> = a.y_mdot(th, dth, v) * &phi_paper;
        let ymd_planar: Col<f64> = b.y_mdot(th, dth, v) * &phi_planar;
        assert_close_col(ymd_paper.as_ref(), ymd_planar.as_ref(), TOL, "Y_Mdot phi");
    }
}

/// The general arm built from the paper's links has the paper's lengths.
#[test]
fn equivalent_arm_has_paper_geometry() {
    let planar = PaperArm.to_planar_arm();
    assert_eq!(planar.lengths(), &PaperArm::LINK_LENGTHS);
    assert_eq!(planar.num_parameters(), 8);
}
