//! A scenario file from Rust: load `scenarios/examples/third-order-arm.toml`, print what `resilient check` prints,
//! run it, and write its trajectory.
//!
//! Run: `cargo run --release -p resilient --example scenario_file [-- OUT.csv]` (default: the system's temporary
//! directory).

use resilient::output::trajectory_csv;
use resilient::scenario::load_file;
use resilient::simulation::simulate;

fn main() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/examples/third-order-arm.toml");
    let file = match load_file(path) {
        Ok(file) => file,
        Err(error) => {
            eprintln!("{error}");
            std::process::exit(2);
        }
    };
    print!("{}", file.report());
    let result = simulate(&file.scenario).expect("the run can be carried out");
    println!("MSE per subsystem: {:?}", result.metrics.mse);
    println!("converged: {}", result.metrics.converged);
    let out = std::env::args_os()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("third-order-arm.csv"));
    if let Err(error) = std::fs::write(&out, trajectory_csv(&result.trajectory)) {
        eprintln!("{}: {error}", out.display());
        std::process::exit(1);
    }
    println!("trajectory: {}", out.display());
}
