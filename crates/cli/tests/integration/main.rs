//! The `resilient` binary driven as a user would: one test binary (one link) for every CLI test, with one harness.

mod util;

mod bad_inputs;
mod bounds;
mod exit_codes;
mod experiments;
mod fuzz_values;
mod golden;
mod matrix;
mod messages;
mod paper;
mod readme;
mod resume;
mod robust;
mod scenario_files;
mod simulate;
