//! Network anomalies (Section II.B, eq. 25, 27; docs/model.md §4).
//!
//! Each subsystem `j` broadcasts its state on channel `j`; its own controller and every neighbour that reads it
//! receive what the channel delivers. An [`AnomalyWindow`] `h` = (start `t_h`, duration `t_d,h`, attacked channels
//! `B_h`, kind) corrupts what the attacked channels deliver during `[t_h, t_h + t_d,h)`. The kind is an
//! [`AnomalyKind`]; the paper's replay ([`Replay`]) delivers `x_j(t − τ_h)` instead of `x_j(t)`.
//!
//! * [`AnomalySchedule`] validates a set of windows (finite, positive durations and delays, known channels, no
//!   overlap on a channel), answers the flag `J(t)` and the resting times `t_r,h`, and plans the
//!   [`SegmentPlan`]: the breakpoints an integrator must step onto.
//! * [`ChannelLayer`] turns true states into received states for the current segment.
//! * [`kinds`] holds the built-in kinds, one file each, and [`registry`] the one list of kinds every user
//!   iterates (built-in and registered at run time), each described by a [`KindDescriptor`]: its parameter keys,
//!   magnitude, colour and constructor.
//! * [`ScheduleParameter`] and [`Target`] name what experiments vary and theorems bound (durations, resting times,
//!   delays, …) and which windows a change targets.

mod channel;
pub mod descriptor;
mod kind;
pub mod kinds;
mod parameter;
pub mod registry;
mod schedule;
mod segments;

pub use channel::{ChannelLayer, PastValues};
pub use descriptor::{
    Colour, KindDescriptor, KindParameters, MagnitudeDescriptor, ParameterDescriptor, ParameterShape, ParameterValue,
};
pub use kind::{AnomalyKind, ChannelSource, CorruptionContext, DeliveryContext};
pub use kinds::bias::Bias;
pub use kinds::drop::PacketDrop;
pub use kinds::hold::Hold;
pub use kinds::noise::Noise;
pub use kinds::ramp::Ramp;
pub use kinds::replay::Replay;
pub use kinds::scale::Scale;
pub use kinds::{ComponentValues, splitmix64};
pub use parameter::{ScheduleParameter, Target};
pub use registry::RegistryError;
pub use schedule::{AnomalySchedule, AnomalyWindow, ReplayMode, ScheduleError};
pub use segments::{MAX_KINK_PROPAGATIONS, SegmentPlan};
