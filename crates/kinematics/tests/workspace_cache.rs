//! Task maps that cache per-`θ` terms in their workspace (the planar map,
//! the spatial chain's tool position and tool pose) give, with one
//! workspace reused across changing states, the results of a fresh
//! workspace per call: the cache is keyed on the bits of `θ`.

use faer::{Col, Mat};
use proptest::prelude::*;
use selfmotion_kinematics::{ChainPoseMap, ChainTaskMap, PlanarTask, PlanarTaskMap, TaskMap};
use selfmotion_model::chain::SerialChain;

/// `x`, `J`, `J̇` and the second rate of `map` at `(θ, θ̇)` with workspace `ws`.
fn outputs<T: TaskMap>(
    map: &T,
    ws: &mut T::Workspace,
    theta: &Col<f64>,
    dtheta: &Col<f64>,
) -> Vec<Mat<f64>> {
    let (m, n) = (map.task_dim(), map.dof());
    let mut x = Col::zeros(m);
    map.position(ws, theta.as_ref(), x.as_mut()).unwrap();
    let mut out = vec![
        x.as_mat().to_owned(),
        Mat::zeros(m, n),
        Mat::zeros(m, n),
        Mat::zeros(m, n),
    ];
    map.jacobian(ws, theta.as_ref(), out[1].as_mut()).unwrap();
    map.jacobian_rate(ws, theta.as_ref(), dtheta.as_ref(), out[2].as_mut())
        .unwrap();
    map.jacobian_second_rate(
        ws,
        theta.as_ref(),
        dtheta.as_ref(),
        theta.as_ref(),
        out[3].as_mut(),
    )
    .unwrap();
    out
}

/// Runs `states` (each repeated `repeat` more times, and each followed by
/// the first state again) through one workspace of `map` and checks every
/// result against a fresh workspace's; `joints` maps a sample to `(θ, θ̇)`.
fn reused_matches_fresh<T: TaskMap>(
    map: &T,
    states: &[([f64; 7], usize)],
    joints: impl Fn(&[f64; 7]) -> (Col<f64>, Col<f64>),
) -> Result<(), TestCaseError> {
    let mut shared = map.workspace();
    let first = states[0].0;
    for (values, repeat) in states {
        for (values, repeat) in [(values, *repeat), (&first, 0)] {
            let (theta, dtheta) = joints(values);
            for _ in 0..=repeat {
                let reused = outputs(map, &mut shared, &theta, &dtheta);
                let fresh = outputs(map, &mut map.workspace(), &theta, &dtheta);
                prop_assert_eq!(reused, fresh);
            }
        }
    }
    Ok(())
}

/// The Panda of `robots/panda.urdf`.
fn panda() -> SerialChain {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/panda.urdf");
    SerialChain::from_urdf_file(urdf, "panda_tool").unwrap()
}

proptest! {
    /// The planar map (its workspace keeps the sines and cosines of the last
    /// θ), with and without orientation.
    #[test]
    fn planar_cache_is_exact(
        n in 3usize..8,
        orientation in any::<bool>(),
        states in prop::collection::vec((prop::array::uniform7(-4.0f64..4.0), 0usize..3), 1..8),
    ) {
        let task = if orientation && n > 3 { PlanarTask::PositionAndOrientation } else { PlanarTask::Position };
        let lengths: Vec<f64> = (0..n).map(|k| 0.5 - 0.05 * k as f64).collect();
        let map = PlanarTaskMap::new(&lengths, task).unwrap();
        reused_matches_fresh(&map, &states, |v| {
            (Col::from_fn(n, |i| v[i]), Col::from_fn(n, |i| v[(i + 3) % 7] - 1.0))
        })?;
    }

    /// The Panda's tool-position map (its workspace keeps the forward pass of
    /// the last θ).
    #[test]
    fn chain_cache_is_exact(
        states in prop::collection::vec((prop::array::uniform7(-2.5f64..2.5), 0usize..3), 1..8),
    ) {
        let map = ChainTaskMap::new(&panda()).unwrap();
        reused_matches_fresh(&map, &states, |v| {
            (Col::from_fn(7, |i| v[i]), Col::from_fn(7, |i| v[(i + 3) % 7] - 1.0))
        })?;
    }

    /// The Panda's tool-pose map (m = 6, its workspace keeps the tool pose of
    /// the last θ), within 0.4 rad of the reference pose (far from the
    /// orientation singularity).
    #[test]
    fn chain_pose_cache_is_exact(
        states in prop::collection::vec((prop::array::uniform7(-0.4f64..0.4), 0usize..3), 1..8),
    ) {
        let chain = panda();
        let theta0 = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];
        let reference = ChainPoseMap::tool_orientation(&chain, Col::from_fn(7, |i| theta0[i]).as_ref()).unwrap();
        let map = ChainPoseMap::new(&chain, reference).unwrap();
        reused_matches_fresh(&map, &states, |v| {
            (Col::from_fn(7, |i| theta0[i] + v[i]), Col::from_fn(7, |i| v[(i + 3) % 7] - 0.1))
        })?;
    }
}
