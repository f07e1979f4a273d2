//! The heap a loaded scenario file keeps per subsystem: a counting global allocator measures the live bytes of files
//! of 100 and 200 pendulums (the paper's expressions, an interconnection term each and an expression Ω), and the
//! difference per added pendulum is the cost of one subsystem: its expressions with their derivative programs, its
//! controller and its share of the network. The expressions alone are measured too, compiled one by one.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use resilient_scenario::expression::{Expression, Input, Resolved, Variable, parse};
use resilient_scenario::load_str;

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded unchanged to the system allocator.
        let pointer = unsafe { System.alloc(layout) };
        if !pointer.is_null() {
            LIVE.fetch_add(layout.size(), Ordering::Relaxed);
        }
        pointer
    }

    unsafe fn dealloc(&self, pointer: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(pointer, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, pointer: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: forwarded unchanged to the system allocator.
        let new = unsafe { System.realloc(pointer, layout, new_size) };
        if !new.is_null() {
            LIVE.fetch_add(new_size, Ordering::Relaxed);
            LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        }
        new
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A ring of `n` pendulums, each read by the next through `sin(previous.x1)`.
fn ring(n: usize) -> String {
    let mut text = String::from(
        "[parameters]\ng = 10\nG = 9.81\nMp = 2\n\n[defaults]\norder = 2\ninitial_state = [3, 2]\ngain = 2\n\
         nominal = \"-(m*g*l/G)*sin(x1) - (Mp/G)*x2\"\nuncertainty = \"x1*cos(x2*x2)\"\n\
         omega = \"1 + x1*x1 + abs(x2)\"\n",
    );
    for i in 0..n {
        let previous = (i + n - 1) % n;
        text.push_str(&format!(
            "\n[[subsystem]]\nname = \"p{i}\"\nparameters = {{ m = {}, l = 0.5 }}\n\
             interconnection = \"sin(p{previous}.x1)\"\n",
            10 + i % 7
        ));
    }
    text.push_str("\n[simulation]\nhorizon = 1\n");
    text
}

/// Live heap bytes of the loaded file of `n` pendulums (its text not included).
fn loaded_bytes(n: usize) -> usize {
    let text = ring(n);
    let before = LIVE.load(Ordering::Relaxed);
    let file = load_str(&text, "ring.toml").unwrap_or_else(|e| panic!("{e}"));
    let after = LIVE.load(Ordering::Relaxed);
    assert_eq!(file.expressions.len(), n);
    drop(file);
    after - before
}

/// Bytes of one pendulum's four expressions (α_i, η_i, χ_ij, Ω_i) compiled with their derivatives: what they keep
/// on the heap and the structs themselves.
fn expression_bytes() -> usize {
    let resolve = |name: &str| match name {
        "x1" | "p0.x1" => Ok(Resolved::Variable(Variable::State(0))),
        "x2" => Ok(Resolved::Variable(Variable::State(1))),
        "m" | "g" | "l" | "G" | "Mp" => Ok(Resolved::Constant(1.5)),
        other => Err(format!("unknown name `{other}`")),
    };
    let texts = ["-(m*g*l/G)*sin(x1) - (Mp/G)*x2", "x1*cos(x2*x2)", "sin(p0.x1)", "1 + x1*x1 + abs(x2)"];
    let parsed: Vec<_> = texts.iter().map(|text| parse(text, &resolve).unwrap()).collect();
    let before = LIVE.load(Ordering::Relaxed);
    let expressions: Vec<Expression> = texts
        .iter()
        .zip(&parsed)
        .map(|(text, parsed)| {
            Expression::compile(text, parsed, |v| match v {
                Variable::State(k) => Input::State(k as u32),
                other => unreachable!("{other:?}"),
            })
            .unwrap()
        })
        .collect();
    let after = LIVE.load(Ordering::Relaxed);
    assert!(expressions.iter().all(Expression::is_differentiable));
    after - before
}

/// The only test of this binary, so no other test allocates while it counts.
#[test]
fn a_subsystem_of_a_loaded_file_keeps_at_most_2_kb() {
    let expressions = expression_bytes();
    println!("four expressions with their derivatives keep {expressions} bytes");
    assert!(expressions <= 1536, "{expressions} bytes for four expressions");

    // Warm-up: one-time allocations (thread-locals, lazily built tables) are not a subsystem's.
    loaded_bytes(10);
    let (small, large) = (loaded_bytes(100), loaded_bytes(200));
    assert!(large > small, "{large} ≤ {small}: the counter sees the subsystems");
    let per_subsystem = (large - small) / 100;
    println!("a loaded subsystem keeps {per_subsystem} bytes ({small} bytes for 100, {large} for 200)");
    assert!(per_subsystem <= 2048, "{per_subsystem} bytes per subsystem");
}
