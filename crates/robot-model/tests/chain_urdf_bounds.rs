//! Regression tests for issue 12, "Bounded resources": the URDF reader
//! bounds the nesting depth and the size of its input before parsing, and
//! reads a long chain in time proportional to its length.

use selfmotion_model::ModelError;
use selfmotion_model::chain::{MAX_URDF_BYTES, MAX_URDF_DEPTH, SerialChain};
use std::time::Instant;

/// `levels` nested `<link>` elements inside a robot.
fn nested(levels: usize) -> String {
    format!(
        r#"<robot name="deep">{}{}</robot>"#,
        "<link name=\"a\">".repeat(levels),
        "</link>".repeat(levels)
    )
}

fn is_too_large(err: &ModelError, what: &str) -> bool {
    matches!(err, ModelError::TooLarge { what: w, .. } if w.contains(what))
}

#[test]
fn issue_12_deeply_nested_xml_is_refused_before_parsing() {
    let err = SerialChain::from_urdf_str(&nested(15_000), "a").unwrap_err();
    assert!(is_too_large(&err, "nesting depth"), "{err:?}");
    assert!(err.to_string().contains("64"), "{err}");
    // On a small stack too, where the parser used to overflow at 4,000.
    let thread = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(|| SerialChain::from_urdf_str(&nested(4_000), "a").unwrap_err())
        .unwrap();
    let err = thread.join().unwrap();
    assert!(is_too_large(&err, "nesting depth"), "{err:?}");
}

#[test]
fn issue_12_nesting_at_the_bound_reaches_the_parser() {
    // At the bound the text is parsed (and refused for what it is); comments,
    // quoted '>' and self-closing tags do not count as levels.
    let xml = nested(MAX_URDF_DEPTH - 1).replacen(
        "<link name=\"a\">",
        "<link name=\"a\"><!-- <x><y><z> --><visual name=\"q>\"/>",
        1,
    );
    let err = SerialChain::from_urdf_str(&xml, "a").unwrap_err();
    assert!(matches!(err, ModelError::Urdf { .. }), "{err:?}");
    let err = SerialChain::from_urdf_str(&nested(MAX_URDF_DEPTH), "a").unwrap_err();
    assert!(is_too_large(&err, "nesting depth"), "{err:?}");
}

#[test]
fn issue_12_oversized_text_is_refused() {
    let xml = format!("<robot name=\"big\">{}</robot>", " ".repeat(MAX_URDF_BYTES));
    let err = SerialChain::from_urdf_str(&xml, "a").unwrap_err();
    assert!(is_too_large(&err, "bytes"), "{err:?}");
}

#[cfg(target_os = "linux")]
#[test]
fn issue_12_reading_dev_zero_stops_at_the_size_bound() {
    let err = SerialChain::from_urdf_file("/dev/zero", "a").unwrap_err();
    assert!(is_too_large(&err, "bytes"), "{err:?}");
}

/// A chain of `n` revolute joints, each link with a fixed sensor link hanging
/// from it (so the merge of fixed branches is exercised too).
fn long_chain(n: usize) -> String {
    let inertial = r#"<inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>"#;
    let mut xml = String::from("<robot name=\"long\"><link name=\"l0\"/>");
    for i in 1..=n {
        xml += &format!(
            r#"<link name="l{i}">{inertial}</link><link name="s{i}">{inertial}</link>
            <joint name="j{i}" type="continuous"><origin xyz="0 0 0.1" rpy="0.1 0 0"/><parent link="l{p}"/><child link="l{i}"/><axis xyz="0 0 1"/></joint>
            <joint name="f{i}" type="fixed"><origin xyz="0.02 0 0"/><parent link="l{i}"/><child link="s{i}"/></joint>"#,
            p = i - 1
        );
    }
    xml + "</robot>"
}

/// Seconds to read `xml` (best of three).
fn read_time(xml: &str, tool: &str) -> f64 {
    (0..3)
        .map(|_| {
            let start = Instant::now();
            let chain = SerialChain::from_urdf_str(xml, tool).unwrap();
            assert!(chain.dof() > 0);
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn issue_12_long_chain_reads_in_linear_time() {
    let (short, long) = (1_000, 5_000);
    let small = read_time(&long_chain(short), &format!("l{short}"));
    let big = read_time(&long_chain(long), &format!("l{long}"));
    let chain = SerialChain::from_urdf_str(&long_chain(long), &format!("l{long}")).unwrap();
    assert_eq!(chain.dof(), long);
    // Five times the size: a linear reader takes about 5 times as long, a
    // quadratic one 25 times.
    eprintln!("{short} joints: {small:.3} s, {long} joints: {big:.3} s");
    assert!(
        big < 12.0 * small,
        "{short} joints: {small:.3} s, {long} joints: {big:.3} s"
    );
}
