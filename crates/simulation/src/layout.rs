//! The columns of a trajectory (docs/model.md §5), defined once: what the simulator writes, what a scenario's
//! memory check counts, and what a reader of `trajectory.csv` parses back.
//!
//! The order is `t`; the states `x{i}_{k}` of every recorded subsystem; the received states `r{i}_{k}`; the controls
//! `u{i}`; the bounding parameters `lambda{i}` (λ̂_i); the weight norms `theta_norm{i}` (‖θ̂_i‖); the anomaly flag `J`;
//! and with `record_weights` every weight `theta{i}_{k}` (θ̂_ik). Subsystems and components are 1-based in the names.

/// One column of a trajectory. Indices are 0-based; the names are 1-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Column {
    /// `t`.
    Time,
    /// `x{i}_{k}`: the true state x_ik.
    State {
        /// Subsystem i.
        subsystem: usize,
        /// Component k.
        component: usize,
    },
    /// `r{i}_{k}`: the state the controllers received over the network.
    Received {
        /// Subsystem i.
        subsystem: usize,
        /// Component k.
        component: usize,
    },
    /// `u{i}`: the control input (eq. 13, 17).
    Control {
        /// Subsystem i.
        subsystem: usize,
    },
    /// `lambda{i}`: the bounding-parameter estimate λ̂_i.
    BoundingParameter {
        /// Subsystem i.
        subsystem: usize,
    },
    /// `theta_norm{i}`: ‖θ̂_i‖₂.
    WeightNorm {
        /// Subsystem i.
        subsystem: usize,
    },
    /// `J`: the anomaly flag J(t).
    Flag,
    /// `theta{i}_{k}`: one weight θ̂_ik.
    Weight {
        /// Subsystem i.
        subsystem: usize,
        /// Weight k.
        index: usize,
    },
}

impl Column {
    /// The column's name in `trajectory.csv`.
    pub fn name(&self) -> String {
        match *self {
            Column::Time => "t".into(),
            Column::State { subsystem, component } => resilient_model::state_label(subsystem, component),
            Column::Received { subsystem, component } => format!("r{}_{}", subsystem + 1, component + 1),
            Column::Control { subsystem } => format!("u{}", subsystem + 1),
            Column::BoundingParameter { subsystem } => format!("lambda{}", subsystem + 1),
            Column::WeightNorm { subsystem } => format!("theta_norm{}", subsystem + 1),
            Column::Flag => "J".into(),
            Column::Weight { subsystem, index } => format!("theta{}_{}", subsystem + 1, index + 1),
        }
    }

    /// The column a name denotes (the inverse of [`name`](Self::name)); `None` for any other text.
    pub fn parse(name: &str) -> Option<Column> {
        fn number(text: &str) -> Option<usize> {
            let n: usize = text.parse().ok()?;
            (n >= 1 && text.chars().all(|c| c.is_ascii_digit()) && !text.starts_with('0')).then(|| n - 1)
        }
        fn pair(text: &str) -> Option<(usize, usize)> {
            let (a, b) = text.split_once('_')?;
            Some((number(a)?, number(b)?))
        }
        match name {
            "t" => return Some(Column::Time),
            "J" => return Some(Column::Flag),
            _ => {}
        }
        if let Some(rest) = name.strip_prefix("theta_norm") {
            return number(rest).map(|subsystem| Column::WeightNorm { subsystem });
        }
        if let Some(rest) = name.strip_prefix("theta") {
            return pair(rest).map(|(subsystem, index)| Column::Weight { subsystem, index });
        }
        if let Some(rest) = name.strip_prefix("lambda") {
            return number(rest).map(|subsystem| Column::BoundingParameter { subsystem });
        }
        if let Some(rest) = name.strip_prefix('x') {
            return pair(rest).map(|(subsystem, component)| Column::State { subsystem, component });
        }
        if let Some(rest) = name.strip_prefix('r') {
            return pair(rest).map(|(subsystem, component)| Column::Received { subsystem, component });
        }
        if let Some(rest) = name.strip_prefix('u') {
            return number(rest).map(|subsystem| Column::Control { subsystem });
        }
        None
    }
}

/// The columns of a run's trajectory, and where each block starts in a row.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryLayout {
    /// The recorded subsystems (0-based), in order.
    recorded: Vec<usize>,
    /// Their orders n_i.
    orders: Vec<usize>,
    /// Their weight counts, when every weight is recorded (else empty).
    weights: Vec<usize>,
}

impl TrajectoryLayout {
    /// The layout that records `recorded` (orders and weight counts given for every subsystem of the network), with
    /// every weight when `record_weights`.
    pub fn new(recorded: Vec<usize>, orders: &[usize], weight_counts: &[usize], record_weights: bool) -> Self {
        let subsystem_orders = recorded.iter().map(|&i| orders[i]).collect();
        let weights = if record_weights { recorded.iter().map(|&i| weight_counts[i]).collect() } else { Vec::new() };
        Self { recorded, orders: subsystem_orders, weights }
    }

    /// The recorded subsystems (0-based).
    pub fn recorded(&self) -> &[usize] {
        &self.recorded
    }

    fn state_count(&self) -> usize {
        self.orders.iter().sum()
    }

    /// The first state column (`x` of the first recorded subsystem).
    pub fn states_start(&self) -> usize {
        1
    }

    /// The first received-state column.
    pub fn received_start(&self) -> usize {
        1 + self.state_count()
    }

    /// The first control column `u`; the bounding parameters follow after one column per recorded subsystem, then
    /// the weight norms.
    pub fn controls_start(&self) -> usize {
        1 + 2 * self.state_count()
    }

    /// The flag column `J`.
    pub fn flag(&self) -> usize {
        self.controls_start() + 3 * self.recorded.len()
    }

    /// The number of columns.
    pub fn width(&self) -> usize {
        self.flag() + 1 + self.weights.iter().sum::<usize>()
    }

    /// Every column, in order.
    pub fn columns(&self) -> Vec<Column> {
        let mut columns = vec![Column::Time];
        for received in [false, true] {
            for (&subsystem, &order) in self.recorded.iter().zip(&self.orders) {
                columns.extend((0..order).map(|component| {
                    if received {
                        Column::Received { subsystem, component }
                    } else {
                        Column::State { subsystem, component }
                    }
                }));
            }
        }
        columns.extend(self.recorded.iter().map(|&subsystem| Column::Control { subsystem }));
        columns.extend(self.recorded.iter().map(|&subsystem| Column::BoundingParameter { subsystem }));
        columns.extend(self.recorded.iter().map(|&subsystem| Column::WeightNorm { subsystem }));
        columns.push(Column::Flag);
        for (&subsystem, &count) in self.recorded.iter().zip(&self.weights) {
            columns.extend((0..count).map(|index| Column::Weight { subsystem, index }));
        }
        columns
    }

    /// Every column's name, in order.
    pub fn names(&self) -> Vec<String> {
        self.columns().iter().map(Column::name).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_to_their_columns() {
        let layout = TrajectoryLayout::new(vec![0, 2], &[2, 1, 3], &[4, 4, 2], true);
        let columns = layout.columns();
        assert_eq!(columns.len(), layout.width());
        assert_eq!(
            layout.names().join(","),
            "t,x1_1,x1_2,x3_1,x3_2,x3_3,r1_1,r1_2,r3_1,r3_2,r3_3,u1,u3,lambda1,lambda3,theta_norm1,theta_norm3,J,\
             theta1_1,theta1_2,theta1_3,theta1_4,theta3_1,theta3_2"
        );
        for column in columns {
            assert_eq!(Column::parse(&column.name()), Some(column));
        }
        assert_eq!(layout.received_start(), 6);
        assert_eq!(layout.controls_start(), 11);
        assert_eq!(layout.flag(), 17);
        for name in ["x0_1", "x1", "x1_", "x01_1", "theta_norm", "y1_1", "u", "lambda1x", ""] {
            assert_eq!(Column::parse(name), None, "{name}");
        }
    }
}
