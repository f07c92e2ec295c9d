//! A plain-loop mutation fuzzer (no sanitizer, no coverage feedback): seeds
//! mutated by byte edits, splices of other seeds and insertions of tokens
//! that parsers mishandle (`nan`, `inf`, `1e400`, deep nesting, huge
//! counts). Shared by the `fuzz_*` tests, which are `#[ignore]`d so that the
//! default test run does not spend their time budget.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::{Duration, Instant};

/// Tokens spliced into inputs.
const TOKENS: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "1e400",
    "-1e308",
    "0",
    "-0",
    "1e-320",
    "\"",
    "<",
    ">",
    "/>",
    "</link>",
    "<link name=\"x\">",
    "<joint name=\"j1\" type=\"revolute\">",
    "<mimic joint=\"j1\"/>",
    "<limit lower=\"nan\" upper=\"1\"/>",
    "<!--",
    "-->",
    "<![CDATA[",
    "&amp;",
    "&#0;",
    "\u{0}",
    ",",
    "=",
    "[",
    "]",
    "{",
    "}",
    "\"theta\":",
    "null",
    "--theta",
    "--lock",
    "--coulomb",
    "--phi",
    "--states",
    "--urdf",
    "--tool",
    "--model",
];

/// xorshift64*: deterministic, seeded, good enough to pick mutations.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }

    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// One mutation of `input`, with material from `seeds`.
pub fn mutate(rng: &mut Rng, input: &[u8], seeds: &[Vec<u8>]) -> Vec<u8> {
    let mut out = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(out.len() + 1);
        match rng.below(6) {
            0 if !out.is_empty() => {
                let i = rng.below(out.len());
                out[i] ^= 1 << rng.below(8);
            }
            1 => {
                let end = (at + rng.below(16)).min(out.len());
                out.drain(at..end);
            }
            2 => {
                let token = TOKENS[rng.below(TOKENS.len())].as_bytes();
                out.splice(at..at, token.iter().copied());
            }
            3 => {
                let seed = &seeds[rng.below(seeds.len())];
                let start = rng.below(seed.len());
                let end = (start + rng.below(200)).min(seed.len());
                out.splice(at..at, seed[start..end].iter().copied());
            }
            4 if !out.is_empty() => {
                let start = rng.below(out.len());
                let end = (start + rng.below(64)).min(out.len());
                let copy: Vec<u8> = out[start..end].repeat(1 + rng.below(8));
                out.splice(at..at, copy);
            }
            _ => {
                // Replace a number with a token.
                let digits = out.iter().skip(at).position(u8::is_ascii_digit);
                if let Some(d) = digits {
                    let start = at + d;
                    let len = out[start..]
                        .iter()
                        .take_while(|b| b.is_ascii_digit() || **b == b'.' || **b == b'e')
                        .count();
                    let token = TOKENS[rng.below(10)].as_bytes();
                    out.splice(start..start + len, token.iter().copied());
                }
            }
        }
    }
    out
}

/// Runs `target` on mutations of `seeds` for `SELFMOTION_FUZZ_SECONDS`
/// seconds (default `default_seconds`); panics, with the input saved under
/// `target/fuzz-crashes/NAME-*.bin`, on the first input that makes `target`
/// panic. Returns the number of cases run.
pub fn run(name: &str, seeds: &[Vec<u8>], default_seconds: u64, target: impl Fn(&[u8])) -> usize {
    let seconds = std::env::var("SELFMOTION_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default_seconds);
    let budget = Duration::from_secs(seconds);
    let mut rng = Rng::new(0x5e1f_0000 ^ name.len() as u64);
    let mut corpus: Vec<Vec<u8>> = seeds.to_vec();
    let start = Instant::now();
    let mut cases = 0;
    std::panic::set_hook(Box::new(|_| {}));
    while start.elapsed() < budget {
        let base = &corpus[rng.below(corpus.len())];
        let input = mutate(&mut rng, base, seeds);
        cases += 1;
        if catch_unwind(AssertUnwindSafe(|| target(&input))).is_err() {
            let _ = std::panic::take_hook();
            let dir = concat!(env!("CARGO_TARGET_TMPDIR"), "/fuzz-crashes");
            std::fs::create_dir_all(dir).unwrap();
            let path = format!("{dir}/{name}-{cases}.bin");
            std::fs::write(&path, &input).unwrap();
            panic!("{name}: case {cases} panicked; input saved to {path}");
        }
        // Keep some mutants as bases, so that edits accumulate.
        if rng.below(8) == 0 && input.len() < 1 << 16 {
            if corpus.len() < 256 {
                corpus.push(input);
            } else {
                let i = rng.below(corpus.len());
                corpus[i] = input;
            }
        }
    }
    let _ = std::panic::take_hook();
    eprintln!("{name}: {cases} cases in {seconds} s, no panic");
    cases
}
