//! The shared argument checks: a non-finite entry is found at every position
//! of contiguous and strided vectors of every length (the fast path works in
//! lanes of eight plus a tail), with its index and value; finite input of any
//! sign and size passes.

use faer::{Col, Mat};
use proptest::prelude::*;
use selfmotion_linalg::LinalgError;
use selfmotion_linalg::check::check_col;

proptest! {
    #[test]
    fn finds_a_non_finite_entry_anywhere(
        values in prop::collection::vec(-1e300f64..1e300, 0..40),
        position in any::<prop::sample::Index>(),
        bad in prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
    ) {
        let n = values.len();
        let v = Col::from_fn(n, |i| values[i]);
        prop_assert!(check_col("v", v.as_ref(), n).is_ok());
        // The same entries as a strided column (a row of a 2×n matrix).
        let strided = Mat::from_fn(2, n, |_, j| values[j]);
        prop_assert!(check_col("v", strided.row(1).transpose(), n).is_ok());
        if n == 0 {
            return Ok(());
        }
        let k = position.index(n);
        let mut with_bad = v.clone();
        with_bad[k] = bad;
        let mut strided_bad = strided.clone();
        strided_bad[(1, k)] = bad;
        for view in [with_bad.as_ref(), strided_bad.row(1).transpose()] {
            match check_col("v", view, n) {
                Err(LinalgError::NonFinite { what: "v", index, value }) => {
                    prop_assert_eq!(index, k);
                    prop_assert!(value.is_nan() == bad.is_nan() && (value.is_nan() || value == bad));
                }
                other => prop_assert!(false, "{other:?}"),
            }
        }
    }
}

#[test]
fn wrong_length_is_a_dimension_error() {
    let v = Col::<f64>::zeros(3);
    assert!(matches!(
        check_col("v", v.as_ref(), 4),
        Err(LinalgError::Dimension {
            what: "v",
            rows: 3,
            expected_rows: 4,
            ..
        })
    ));
    // Signed zeros, subnormals and the largest finite values pass.
    let edge = Col::from_fn(9, |i| {
        [
            -0.0,
            0.0,
            f64::MIN_POSITIVE / 2.0,
            f64::MAX,
            f64::MIN,
            1.0,
            -1.0,
            5e-324,
            2.0,
        ][i]
    });
    assert!(check_col("edge", edge.as_ref(), 9).is_ok());
}
