//! After `workspace()`, none of the six evaluations allocates.

mod common;

use common::*;
use faer::{Col, Mat};
use selfmotion_model::{Dynamics, PaperArm, PlanarArm, PlanarLink, Plane};

fn assert_no_allocation<D: Dynamics>(model: &D, phi: &Col<f64>) {
    let (n, p) = (model.dof(), model.num_parameters());
    let mut ws = model.workspace();
    let th = Col::<f64>::from_fn(n, |i| 0.3 + 0.2 * i as f64);
    let dth = Col::<f64>::from_fn(n, |i| 0.5 - 0.1 * i as f64);
    let v = Col::<f64>::from_fn(n, |i| 1.0 + i as f64);
    let mut y = Mat::<f64>::zeros(n, p);
    let mut m = Mat::<f64>::zeros(n, n);
    let mut nl = Col::<f64>::zeros(n);
    let info = allocation_counter::measure(|| {
        model
            .inertia_regressor(&mut ws, th.as_ref(), v.as_ref(), y.as_mut())
            .unwrap();
        model
            .nonlinear_regressor(&mut ws, th.as_ref(), dth.as_ref(), y.as_mut())
            .unwrap();
        model
            .inertia_rate_regressor(&mut ws, th.as_ref(), dth.as_ref(), v.as_ref(), y.as_mut())
            .unwrap();
        model
            .inertia(&mut ws, th.as_ref(), phi.as_ref(), m.as_mut())
            .unwrap();
        model
            .nonlinear(
                &mut ws,
                th.as_ref(),
                dth.as_ref(),
                phi.as_ref(),
                nl.as_mut(),
            )
            .unwrap();
        model
            .inertia_rate(&mut ws, th.as_ref(), dth.as_ref(), phi.as_ref(), m.as_mut())
            .unwrap();
    });
    assert_eq!(info.count_total, 0, "{info:?}");
    // The evaluations did produce something.
    assert!(max_abs(m.as_ref()) > 0.0 && max_abs(nl.as_mat()) > 0.0);
}

#[test]
fn paper_arm_does_not_allocate() {
    assert_no_allocation(&PaperArm, &PaperArm::printed_parameters());
}

#[test]
fn seven_link_arm_does_not_allocate() {
    let links: Vec<PlanarLink> = (0..7)
        .map(|i| PlanarLink {
            length: 0.3 + 0.05 * i as f64,
            mass: 2.0 - 0.2 * i as f64,
            com: 0.1,
            inertia: 0.02,
            friction: 1.0,
        })
        .collect();
    for plane in [Plane::Horizontal, Plane::Vertical { gravity: 9.81 }] {
        let arm = PlanarArm::new(&links, plane).unwrap();
        assert_no_allocation(&arm, &arm.parameters());
    }
}
