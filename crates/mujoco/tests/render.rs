//! Offscreen renders of the Panda (feature `render`; needs EGL and an
//! OpenGL driver, headless Mesa on CI): a frame has the size asked for and
//! shows something, the arm moves with θ, the drawn trace changes pixels,
//! the files written read back; bad input is an error, never a panic.
//!
//! The renderer's OpenGL context lives in the thread that made it, so each
//! test makes its own.

#![cfg(feature = "render")]

mod common;

use common::panda_plant;
use selfmotion_mujoco::render::{ArmRenderer, Camera, Frame, Overlay, write_gif, write_png};
use selfmotion_mujoco::{MujocoError, PlantSettings};
use std::path::PathBuf;

const THETA: [f64; 7] = [0.3, -0.5, -0.4, -2.2, 0.4, 1.3, 2.3];

fn camera() -> Camera {
    Camera {
        lookat: [0.2, 0.0, 0.4],
        distance: 2.0,
        azimuth: 115.0,
        elevation: -15.0,
    }
}

fn renderer(width: usize, height: usize) -> Result<ArmRenderer, MujocoError> {
    let plant = panda_plant(PlantSettings::exact(&common::panda_chain()));
    ArmRenderer::new(&plant, width, height, camera())
}

/// A 6 cm circle of 64 points around `centre` in the x–z plane.
fn circle(centre: [f64; 3]) -> Vec<[f64; 3]> {
    (0..64)
        .map(|k| {
            let a = std::f64::consts::TAU * f64::from(k) / 63.0;
            [
                centre[0] + 0.06 * a.cos(),
                centre[1],
                centre[2] + 0.06 * a.sin(),
            ]
        })
        .collect()
}

/// Number of pixels in which two frames of one size differ.
fn changed(a: &Frame, b: &Frame) -> usize {
    a.rgb()
        .chunks(3)
        .zip(b.rgb().chunks(3))
        .filter(|(p, q)| p != q)
        .count()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("selfmotion-render-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_frame_has_the_size_asked_for_and_the_overlay_changes_it() {
    let mut r = renderer(640, 480).expect("an offscreen context (EGL)");
    assert_eq!(r.size(), (640, 480));
    let tool = [0.45, 0.0, 0.45];
    let bare = Overlay {
        path: &[],
        trace: &[],
        desired: None,
        tool,
    };
    let plain = r.frame(&THETA, &bare).unwrap();
    assert_eq!((plain.width(), plain.height()), (640, 480));
    assert_eq!(plain.rgb().len(), 640 * 480 * 3);
    let first = &plain.rgb()[..3];
    let distinct = plain.rgb().chunks(3).filter(|p| *p != first).count();
    assert!(
        distinct > 640 * 480 / 10,
        "a near-uniform frame: {distinct} pixels differ from the first"
    );

    // The same state renders the same image.
    assert_eq!(changed(&plain, &r.frame(&THETA, &bare).unwrap()), 0);

    let path = circle(tool);
    let with_path = Overlay {
        path: &path,
        ..bare
    };
    let drawn = r.frame(&THETA, &with_path).unwrap();
    let trace = &path[..32];
    let with_trace = r.frame(&THETA, &Overlay { trace, ..with_path }).unwrap();
    assert!(
        changed(&plain, &drawn) > 200,
        "the path drew {} pixels",
        changed(&plain, &drawn)
    );
    assert!(
        changed(&drawn, &with_trace) > 100,
        "the trace drew {} pixels",
        changed(&drawn, &with_trace)
    );

    // Another pose moves the arm.
    let mut bent = THETA;
    bent[0] += 0.6;
    let moved = r.frame(&bent, &bare).unwrap();
    assert!(
        changed(&plain, &moved) > 1000,
        "{} pixels moved",
        changed(&plain, &moved)
    );
}

#[test]
fn frames_are_written_as_png_and_as_an_animated_gif() {
    let mut r = renderer(320, 240).unwrap();
    let tool = [0.45, 0.0, 0.45];
    let path = circle(tool);
    let frames: Vec<Frame> = (1..=3)
        .map(|k| {
            let overlay = Overlay {
                path: &path,
                trace: &path[..20 * k],
                desired: Some(path[20 * k]),
                tool,
            };
            r.frame(&THETA, &overlay).unwrap()
        })
        .collect();
    let dir = temp_dir("files");
    let png = dir.join("frame.png");
    write_png(&frames[0], &png).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let size = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    assert_eq!((size(16), size(20)), (320, 240));

    let halves: Vec<Frame> = frames.iter().map(Frame::half).collect();
    assert_eq!((halves[0].width(), halves[0].height()), (160, 120));
    let gif = dir.join("run.gif");
    write_gif(&halves, 4, &gif).unwrap();
    let bytes = std::fs::read(&gif).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    let side = |at: usize| u16::from_le_bytes([bytes[at], bytes[at + 1]]);
    assert_eq!((side(6), side(8)), (160, 120));
    // One image descriptor (0x2C after a graphic control extension) per frame.
    let images = bytes.windows(2).filter(|w| w == &[0x00, 0x2C]).count();
    assert!(images >= 3, "{images} image descriptors");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    for (w, h) in [(0, 480), (640, 0), (641, 480), (640, 481)] {
        match renderer(w, h) {
            Err(MujocoError::Invalid { what, .. }) => assert!(what == "width" || what == "height"),
            other => panic!("{w}×{h}: expected an invalid size, got {other:?}"),
        }
    }
    let plant = panda_plant(PlantSettings::exact(&common::panda_chain()));
    for camera in [
        Camera {
            distance: 0.0,
            ..camera()
        },
        Camera {
            azimuth: f64::NAN,
            ..camera()
        },
    ] {
        assert!(matches!(
            ArmRenderer::new(&plant, 64, 48, camera),
            Err(MujocoError::Invalid { .. })
        ));
    }
    let mut r = renderer(64, 48).unwrap();
    let bare = Overlay {
        path: &[],
        trace: &[],
        desired: None,
        tool: [0.4, 0.0, 0.4],
    };
    assert!(matches!(
        r.frame(&THETA[..6], &bare),
        Err(MujocoError::Dimension {
            what: "theta",
            expected: 7,
            got: 6
        })
    ));
    let mut nan = THETA;
    nan[3] = f64::NAN;
    assert!(matches!(
        r.frame(&nan, &bare),
        Err(MujocoError::Invalid {
            what: "theta",
            index: 3,
            ..
        })
    ));
    let bad_trace = [[0.0, f64::INFINITY, 0.0]];
    assert!(matches!(
        r.frame(
            &THETA,
            &Overlay {
                trace: &bad_trace,
                ..bare
            }
        ),
        Err(MujocoError::Invalid {
            what: "trace",
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        r.frame(
            &THETA,
            &Overlay {
                tool: [f64::NAN, 0.0, 0.0],
                ..bare
            }
        ),
        Err(MujocoError::Invalid {
            what: "tool position",
            ..
        })
    ));
    // A path longer than the scene's room is thinned, not refused.
    let long: Vec<[f64; 3]> = (0..10_000)
        .map(|k| [0.4, 1e-5 * f64::from(k), 0.4])
        .collect();
    r.frame(
        &THETA,
        &Overlay {
            path: &long,
            trace: &long,
            ..bare
        },
    )
    .unwrap();

    assert!(matches!(
        Frame::new(0, 4, vec![]),
        Err(MujocoError::Invalid { what: "width", .. })
    ));
    assert!(matches!(
        Frame::new(2, 2, vec![0; 11]),
        Err(MujocoError::Dimension {
            what: "rgb",
            expected: 12,
            got: 11
        })
    ));
    let dir = temp_dir("bad");
    assert!(matches!(
        write_gif(&[], 4, &dir.join("empty.gif")),
        Err(MujocoError::Invalid { what: "frames", .. })
    ));
    let (small, large) = (
        Frame::new(1, 1, vec![0; 3]).unwrap(),
        Frame::new(2, 1, vec![0; 6]).unwrap(),
    );
    assert!(matches!(
        write_gif(&[small.clone(), large], 4, &dir.join("mixed.gif")),
        Err(MujocoError::Invalid {
            what: "frames",
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        write_gif(std::slice::from_ref(&small), 0, &dir.join("still.gif")),
        Err(MujocoError::Invalid { what: "delay", .. })
    ));
    match write_png(&small, &dir.join("no/such/folder/f.png")) {
        Err(MujocoError::Render { message }) => assert!(message.contains("f.png"), "{message}"),
        other => panic!("expected a write error, got {other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
