//! What `resilient check` prints: the subsystems, the neighbour graph, the backstepping constants, the schedule
//! with its resting times, and the warnings.

use std::fmt::Write;

use resilient_controller::OutsideProjection;
use resilient_simulation::{IntegratorChoice, Scenario};
use resilient_text::listing::{Entry, Listing, left_out};

use crate::SubsystemExpressions;

/// A number as the shortest text that reads back to it (`-0` printed as `0`).
fn number(value: f64) -> String {
    if value == 0.0 { "0".into() } else { format!("{value}") }
}

/// A time for tables: rounded to 1e-9 s, trailing zeros dropped (`2.55 + 0.63` shows as `3.18`).
fn time(value: f64) -> String {
    let text = format!("{value:.9}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".into() } else { text.to_string() }
}

fn list(values: &[f64]) -> String {
    format!("[{}]", values.iter().map(|v| number(*v)).collect::<Vec<_>>().join(", "))
}

/// A row-major `n × n` matrix as `[a, b; c, d]`.
fn matrix(values: &[f64], n: usize) -> String {
    let rows: Vec<String> =
        values.chunks(n).map(|row| row.iter().map(|v| number(*v)).collect::<Vec<_>>().join(", ")).collect();
    format!("[{}]", rows.join("; "))
}

/// The warnings about a scenario that is valid but outside what the theory covers, or that the run will cut short.
pub fn warnings(scenario: &Scenario) -> Vec<String> {
    let mut warnings = Vec::new();
    let network = scenario.system().network();
    let horizon = scenario.settings().horizon;
    for (i, controller) in scenario.system().controllers().iter().enumerate() {
        let gain = controller.design().gain();
        if gain <= 1.0 {
            warnings.push(format!(
                "subsystem {} (`{}`): γ = {} ≤ 1; Theorems 1–2 assume γ > 1, so their resilience bounds do not apply",
                i + 1,
                network.name(i),
                number(gain)
            ));
        }
        let outside = controller.estimates_outside_projection();
        if !outside.is_empty() {
            warnings.push(format!(
                "subsystem {} (`{}`): {}; the projection never brings an estimate inside",
                i + 1,
                network.name(i),
                OutsideProjection::describe_all(&outside)
            ));
        }
        let x0 = network.block(scenario.system().initial_state(), i);
        let omega = controller.bounding_function().evaluate(x0);
        if omega < 0.0 {
            warnings.push(format!(
                "subsystem {} (`{}`): Ω_i(x_i(0)) = {} < 0; a bounding function is non-negative (Assumption 3)",
                i + 1,
                network.name(i),
                number(omega)
            ));
        }
    }
    for (k, window) in scenario.schedule().windows().iter().enumerate() {
        if window.end() > horizon {
            warnings.push(format!(
                "anomaly window {} [{} s, {} s) ends after the horizon T = {} s; the run covers [{} s, {} s) of it",
                k + 1,
                time(window.start),
                time(window.end()),
                time(horizon),
                time(window.start),
                time(horizon)
            ));
        }
    }
    warnings
}

/// The report of `resilient check` for a scenario; `expressions` adds the expressions of a scenario file; `listing`
/// says how much of each per-subsystem listing (the subsystems, the graph, the expressions, the constants, the
/// attacked channels, the warnings) to print.
pub fn report(scenario: &Scenario, expressions: Option<&[SubsystemExpressions]>, listing: Listing) -> String {
    let mut out = String::new();
    let network = scenario.system().network();
    let controllers = scenario.system().controllers();
    let m = network.len();
    let listing = listing.for_network(m);
    let _ = writeln!(out, "scenario {}", scenario.name());
    if !scenario.description().is_empty() {
        let _ = writeln!(out, "  {}", scenario.description());
    }
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "subsystems: M = {m}, plant dimension {}, largest order n_m = {}, {} interconnection edges",
        network.state_dimension(),
        network.max_order(),
        network.edge_count()
    );
    let width = network.names().map(|n| n.chars().count()).max().unwrap_or(4).max(4);
    let number_width = m.to_string().len().max(3);
    // The columns of descriptions as wide as their longest entry (a file's Ω can be a long expression).
    let widest = |minimum: usize, describe: &dyn Fn(usize) -> String| {
        (0..m).map(|i| describe(i).chars().count()).fold(minimum, usize::max)
    };
    let omega_width = widest(22, &|i| controllers[i].bounding_function().describe());
    let robust_width = widest(11, &|i| controllers[i].robust_law().describe());
    let basis_width = widest(32, &|i| controllers[i].basis().describe());
    let _ = writeln!(
        out,
        "  {:>number_width$}  {:width$}  {:>5}  {:>6}  {:<omega_width$}  {:<robust_width$}  {:<basis_width$}  x_i(0)",
        "#", "name", "order", "γ", "Ω", "robust law", "basis π"
    );
    listing.write_rows(&mut out, m, "  ", |out, i| {
        let c = &controllers[i];
        let _ = writeln!(
            out,
            "  {:>number_width$}  {:width$}  {:>5}  {:>6}  {:<omega_width$}  {:<robust_width$}  {:<basis_width$}  {}",
            i + 1,
            network.name(i),
            network.order(i),
            number(c.design().gain()),
            c.bounding_function().describe(),
            c.robust_law().describe(),
            c.basis().describe(),
            list(network.block(scenario.system().initial_state(), i))
        );
    });
    let _ = writeln!(out);
    let _ = writeln!(out, "neighbour graph (N_i: the channels subsystem i's controller reads besides its own):");
    // Names joined by commas; a hub's many neighbours as a shortened line.
    let names = |subsystems: &[u32]| {
        let names: Vec<String> = subsystems.iter().map(|&j| network.name(j as usize).to_string()).collect();
        if names.is_empty() { "—".to_string() } else { listing.line(&names, ", ", "subsystems") }
    };
    listing.write_rows(&mut out, m, "  ", |out, i| {
        let (neighbours, readers) = (names(network.neighbours(i)), names(network.readers(i)));
        let _ = writeln!(out, "  {:width$}  reads {neighbours:<40}  read by {readers}", network.name(i));
    });
    if let Some(expressions) = expressions {
        let _ = writeln!(out);
        let _ = writeln!(out, "dynamics, as understood (every operation parenthesised, parameters replaced):");
        let pad = " ".repeat(width);
        listing.write_rows(&mut out, expressions.len(), "  ", |out, i| {
            let e = &expressions[i];
            let _ = writeln!(out, "  {:width$}  α = {}", network.name(i), e.dynamics.nominal().understood());
            let _ = writeln!(out, "  {pad}  η = {}", e.dynamics.uncertainty().understood());
            let terms = e.dynamics.interconnection_terms();
            if e.per_neighbour {
                // A hub's terms, one per neighbour, listed as the subsystems are.
                for entry in listing.entries(terms.len()) {
                    let _ = match entry {
                        Entry::Item(k) => {
                            let neighbour = network.name(network.neighbours(i)[k] as usize);
                            writeln!(out, "  {pad}  χ from {neighbour} = {}", terms[k].understood())
                        }
                        Entry::Omitted(range) => writeln!(out, "  {pad}  {}", left_out(range.len(), "terms χ")),
                    };
                }
            } else if let Some(term) = terms.first() {
                let _ = writeln!(out, "  {pad}  β = {}", term.understood());
            } else {
                let _ = writeln!(out, "  {pad}  β = 0 (no neighbours)");
            }
            if let Some(bound) = &e.bound {
                let _ = writeln!(out, "  {pad}  Ω = {}", bound.expression().understood());
            }
        });
    }
    let _ = writeln!(out);
    let _ = writeln!(out, "backstepping constants (z = T x, x = C z; eq. 19, 23–24):");
    let (mut c_m, mut b_m) = (0.0f64, 0.0f64);
    for c in controllers {
        c_m = c_m.max(c.design().c_max());
        b_m = b_m.max(c.design().b_max());
    }
    listing.write_rows(&mut out, m, "  ", |out, i| {
        let design = controllers[i].design();
        let n = design.order();
        let _ = writeln!(
            out,
            "  {:width$}  C_i = {}  b_i = {}  c̄_i = {}  c_i,m = {}  b_i,m = {}",
            network.name(i),
            matrix(design.inverse(), n),
            list(design.feedforward_error()),
            list(&design.column_sums()),
            number(design.c_max()),
            number(design.b_max())
        );
    });
    let gamma = controllers.iter().map(|c| c.design().gain()).fold(f64::INFINITY, f64::min);
    let _ = writeln!(
        out,
        "  network: c_m = {}, b_m = {}, n_m = {}, γ = min γ_i = {}",
        number(c_m),
        number(b_m),
        network.max_order(),
        number(gamma)
    );
    let _ = writeln!(out);
    let schedule = &scenario.schedule();
    if schedule.is_empty() {
        let _ = writeln!(out, "anomaly schedule: none");
    } else {
        let windows = schedule.windows();
        let _ = writeln!(
            out,
            "anomaly schedule: {} window{}, replay mode `{}`",
            windows.len(),
            if windows.len() == 1 { "" } else { "s" },
            schedule.replay_mode().keyword()
        );
        let resting = schedule.resting_times();
        let _ = writeln!(
            out,
            "  {:>3}  {:>9}  {:>9}  {:>9}  {:<16}  {:<24}  resting time to the next t_r",
            "#", "start t_h", "end", "t_d", "kind", "channels B_h"
        );
        for (k, w) in windows.iter().enumerate() {
            let kind = match w.delay() {
                Some(tau) => format!("{} τ = {}", w.kind.name(), time(tau)),
                None => w.kind.name().to_string(),
            };
            let channels: Vec<String> = w.channels.iter().map(|&c| format!("{}", c + 1)).collect();
            let channels = listing.line(&channels, " ", "channels");
            let rest = resting.get(k).map_or(String::new(), |r| {
                if *r < 0.0 {
                    format!("{} (the next starts before this ends, on other channels)", time(*r))
                } else {
                    time(*r)
                }
            });
            let _ = writeln!(
                out,
                "  {:>3}  {:>9}  {:>9}  {:>9}  {:<16}  {:<24}  {}",
                k + 1,
                time(w.start),
                time(w.end()),
                time(w.duration),
                kind,
                channels,
                rest
            );
        }
    }
    let settings = &scenario.settings();
    let integrator = match settings.integrator {
        IntegratorChoice::Rk4 { dt } => format!("rk4, dt = {} s", number(dt)),
        IntegratorChoice::Dp5 { rtol, atol } => format!("dp5, rtol = {}, atol = {}", number(rtol), number(atol)),
    };
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "simulation: {integrator}, horizon T = {} s, samples every {} s{}",
        time(settings.horizon),
        time(settings.sample_interval),
        if settings.record_weights { ", every weight θ̂_ik written" } else { "" }
    );
    let warnings = warnings(scenario);
    let _ = writeln!(out);
    if warnings.is_empty() {
        let _ = writeln!(out, "no warnings");
    } else {
        for line in warning_lines(&warnings, m, listing, "") {
            let _ = writeln!(out, "{line}");
        }
    }
    out
}

/// A scenario's warnings as the lines `warning: …`; those of a network of more than 12 `subsystems` shortened as
/// `listing` says, with one line for those left out (`warning: … 990 more warnings left out`, then `note`).
pub fn warning_lines(warnings: &[String], subsystems: usize, listing: Listing, note: &str) -> Vec<String> {
    listing
        .for_network(subsystems)
        .entries(warnings.len())
        .into_iter()
        .map(|entry| match entry {
            Entry::Item(k) => format!("warning: {}", warnings[k]),
            Entry::Omitted(range) => format!("warning: {}{note}", left_out(range.len(), "more warnings")),
        })
        .collect()
}
