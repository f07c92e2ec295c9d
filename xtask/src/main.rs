//! Project tasks.
mod figures;
fn main() {}
