//! Evaluating file-defined dynamics allocates nothing: a counting global allocator watches the calls the simulator
//! makes in its inner loop (and the gradients), for the paper's expressions and for a program long enough to run on
//! the large stack.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::PathBuf;

use resilient_scenario::expression::MAX_STACK;
use resilient_scenario::{load_file, load_str};

struct Counting;

thread_local! {
    /// Allocations made by this thread (tests run on parallel threads; each counts its own).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|count| count.set(count.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn evaluation_does_not_allocate() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper/bounded-duration.toml");
    let paper = load_file(path).unwrap().scenario;
    // 100 terms, 200 leaves: a program of about 300 instructions, long enough for the large stack.
    let long: String = (0..100).map(|k| format!("{}.5*x{}", k % 7, 1 + k % 3)).collect::<Vec<_>>().join(" - ");
    let text = format!(
        "[[subsystem]]\nname = \"a\"\norder = 3\ninitial_state = [1, 0, 0]\ngain = 2\nnominal = \"{long}\"\n\
         uncertainty = \"x1*sin(t)\"\nomega = \"1 + x1*x1 + abs(x2)\"\n"
    );
    let large = load_str(&text, "large.toml").unwrap();
    let program = large.expressions[0].dynamics.nominal().program();
    assert_eq!(program.stack_size(), MAX_STACK, "{} instructions: the program runs on the small stack", program.len());
    let large = large.scenario;
    let x = [0.3, -0.7, 1.1, 0.4, -0.2, 0.9, 0.5, -1.2];
    let mut gradient = [0.0; 8];
    let mut sum = 0.0;
    // The counter sees allocations (so a zero below means something).
    let probe = allocations();
    std::hint::black_box(vec![1u8; 16]);
    assert_eq!(allocations(), probe + 1);
    let before = allocations();
    for round in 0..1000 {
        let t = round as f64 * 1e-3;
        for scenario in [&paper, &large] {
            let network = scenario.system().network();
            for i in 0..network.len() {
                let dynamics = network.subsystem(i);
                let state = network.block(&x, i);
                let neighbours = network.neighbour_states(&x, i);
                sum += dynamics.nominal_dynamics(state) + dynamics.model_uncertainty(state, t);
                sum += dynamics.interconnection(&neighbours);
                assert!(dynamics.nominal_gradient(state, &mut gradient[..state.len()]));
                assert!(dynamics.interconnection_gradient(&neighbours, &mut gradient[..neighbours.dimension()]));
                let omega = scenario.system().controllers()[i].bounding_function();
                sum += omega.evaluate(state);
                omega.gradient(state, &mut gradient[..state.len()]);
            }
        }
    }
    let allocations = allocations() - before;
    assert!(sum.is_finite());
    assert_eq!(allocations, 0, "{allocations} allocations in 1000 rounds of evaluations");
}

#[test]
fn unreadable_files_are_reported() {
    let dir = std::env::temp_dir().join(format!("resilient-scenario-unreadable-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let binary = dir.join("binary.toml");
    std::fs::write(&binary, b"name = \"\xff\"\n").unwrap();
    let error = load_file(&binary).unwrap_err().to_string();
    assert!(error.contains("not UTF-8"), "{error}");
    let error = load_file(&dir).unwrap_err().to_string();
    assert!(error.contains("cannot read the scenario file"), "{error}");
    std::fs::remove_dir_all(&dir).unwrap();
}
