//! Misuse returns the right `ModelError` and never panics.

mod common;

use common::*;
use faer::{Col, Mat};
use selfmotion_model::{Dynamics, ModelError, PaperArm, PlanarArm, PlanarLink, Plane};

fn good_link() -> PlanarLink {
    PlanarLink {
        length: 0.5,
        mass: 1.0,
        com: 0.25,
        inertia: 0.01,
        friction: 0.1,
    }
}

#[test]
fn too_few_joints() {
    for links in [vec![], vec![good_link()]] {
        let err = PlanarArm::new(&links, Plane::Horizontal).unwrap_err();
        assert_eq!(
            err,
            ModelError::TooFewJoints {
                what: "planar arm",
                min: 2,
                got: links.len()
            }
        );
    }
}

/// A quantity, how to spoil a link with it, the spoiled value.
type Spoil = (&'static str, fn(&mut PlanarLink), f64);

#[test]
fn non_physical_links() {
    let cases: [Spoil; 8] = [
        ("length", |l| l.length = 0.0, 0.0),
        ("length", |l| l.length = -1.0, -1.0),
        ("mass", |l| l.mass = -2.0, -2.0),
        ("mass", |l| l.mass = 0.0, 0.0),
        ("inertia", |l| l.inertia = -0.1, -0.1),
        ("friction", |l| l.friction = -1.0, -1.0),
        ("com", |l| l.com = f64::INFINITY, f64::INFINITY),
        ("length", |l| l.length = f64::INFINITY, f64::INFINITY),
    ];
    for (what, spoil, value) in cases {
        let mut links = [good_link(); 3];
        spoil(&mut links[2]);
        match PlanarArm::new(&links, Plane::Horizontal).unwrap_err() {
            ModelError::NonPhysical {
                link,
                what: w,
                value: v,
                ..
            } => {
                assert_eq!((link, w), (2, what));
                assert_eq!(v, value);
            }
            e => panic!("{what}: wrong error {e:?}"),
        }
    }
    let mut links = [good_link(); 2];
    links[0].mass = f64::NAN;
    assert!(matches!(
        PlanarArm::new(&links, Plane::Horizontal),
        Err(ModelError::NonPhysical {
            link: 0,
            what: "mass",
            ..
        })
    ));
    assert!(matches!(
        PlanarArm::new(&[good_link(); 2], Plane::Vertical { gravity: f64::NAN }),
        Err(ModelError::NonFinite {
            what: "gravity",
            ..
        })
    ));
}

/// Every evaluation of `model` rejects wrong sizes and NaN with the right error.
fn check_evaluation_errors<D: Dynamics>(model: D) {
    let (n, p) = (model.dof(), model.num_parameters());
    let mut ws = model.workspace();
    let ok = Col::<f64>::zeros(n);
    let short = Col::<f64>::zeros(n - 1);
    let mut nan = Col::<f64>::zeros(n);
    nan[1] = f64::NAN;
    let phi = Col::<f64>::from_fn(p, |_| 1.0);
    let mut phi_nan = phi.clone();
    phi_nan[p - 1] = f64::NAN;
    let mut y = Mat::<f64>::zeros(n, p);
    let mut y_bad = Mat::<f64>::zeros(n, p + 1);
    let mut m = Mat::<f64>::zeros(n, n);
    let mut m_bad = Mat::<f64>::zeros(n + 1, n);
    let mut v = Col::<f64>::zeros(n);
    let mut v_bad = Col::<f64>::zeros(n + 1);

    let dim = |r: Result<(), ModelError>, what: &str| match r {
        Err(ModelError::Dimension { what: w, .. }) => assert_eq!(w, what),
        other => panic!("expected Dimension({what}), got {other:?}"),
    };
    let non_finite = |r: Result<(), ModelError>, what: &str, index: usize| match r {
        Err(ModelError::NonFinite {
            what: w,
            index: i,
            value,
        }) => {
            assert_eq!((w, i), (what, index));
            assert!(value.is_nan());
        }
        other => panic!("expected NonFinite({what}), got {other:?}"),
    };

    dim(
        model.inertia_regressor(&mut ws, short.as_ref(), ok.as_ref(), y.as_mut()),
        "theta",
    );
    dim(
        model.inertia_regressor(&mut ws, ok.as_ref(), short.as_ref(), y.as_mut()),
        "v",
    );
    dim(
        model.inertia_regressor(&mut ws, ok.as_ref(), ok.as_ref(), y_bad.as_mut()),
        "regressor output",
    );
    non_finite(
        model.inertia_regressor(&mut ws, nan.as_ref(), ok.as_ref(), y.as_mut()),
        "theta",
        1,
    );

    dim(
        model.nonlinear_regressor(&mut ws, ok.as_ref(), short.as_ref(), y.as_mut()),
        "dtheta",
    );
    dim(
        model.nonlinear_regressor(&mut ws, ok.as_ref(), ok.as_ref(), y_bad.as_mut()),
        "regressor output",
    );
    non_finite(
        model.nonlinear_regressor(&mut ws, ok.as_ref(), nan.as_ref(), y.as_mut()),
        "dtheta",
        1,
    );

    dim(
        model.inertia_rate_regressor(
            &mut ws,
            ok.as_ref(),
            ok.as_ref(),
            short.as_ref(),
            y.as_mut(),
        ),
        "v",
    );
    dim(
        model.inertia_rate_regressor(
            &mut ws,
            ok.as_ref(),
            ok.as_ref(),
            ok.as_ref(),
            y_bad.as_mut(),
        ),
        "regressor output",
    );
    non_finite(
        model.inertia_rate_regressor(&mut ws, ok.as_ref(), ok.as_ref(), nan.as_ref(), y.as_mut()),
        "v",
        1,
    );

    dim(
        model.inertia(&mut ws, ok.as_ref(), phi.subrows(0, p - 1), m.as_mut()),
        "phi",
    );
    dim(
        model.inertia(&mut ws, ok.as_ref(), phi.as_ref(), m_bad.as_mut()),
        "matrix output",
    );
    non_finite(
        model.inertia(&mut ws, ok.as_ref(), phi_nan.as_ref(), m.as_mut()),
        "phi",
        p - 1,
    );

    dim(
        model.nonlinear(
            &mut ws,
            ok.as_ref(),
            ok.as_ref(),
            phi.as_ref(),
            v_bad.as_mut(),
        ),
        "vector output",
    );
    dim(
        model.nonlinear(
            &mut ws,
            ok.as_ref(),
            short.as_ref(),
            phi.as_ref(),
            v.as_mut(),
        ),
        "dtheta",
    );
    non_finite(
        model.nonlinear(&mut ws, nan.as_ref(), ok.as_ref(), phi.as_ref(), v.as_mut()),
        "theta",
        1,
    );

    dim(
        model.inertia_rate(
            &mut ws,
            ok.as_ref(),
            ok.as_ref(),
            phi.as_ref(),
            m_bad.as_mut(),
        ),
        "matrix output",
    );
    non_finite(
        model.inertia_rate(&mut ws, ok.as_ref(), nan.as_ref(), phi.as_ref(), m.as_mut()),
        "dtheta",
        1,
    );
    non_finite(
        model.inertia_rate(
            &mut ws,
            ok.as_ref(),
            ok.as_ref(),
            phi_nan.as_ref(),
            m.as_mut(),
        ),
        "phi",
        p - 1,
    );
}

#[test]
fn evaluation_errors_paper_arm() {
    check_evaluation_errors(PaperArm);
}

#[test]
fn evaluation_errors_planar_arms() {
    check_evaluation_errors(PlanarArm::new(&[good_link(); 4], Plane::Horizontal).unwrap());
    check_evaluation_errors(
        PlanarArm::new(&[good_link(); 7], Plane::Vertical { gravity: 9.81 }).unwrap(),
    );
    // The fixture helpers agree with the sizes used above.
    assert_eq!(unit(3, 1)[1], 1.0);
}
