//! The one list of anomaly kinds that every user iterates: the scenario loader (which keys a window may give),
//! the threshold command (which kinds `--vary KIND` names), the figures (which colour a window gets).
//!
//! The built-in kinds come first, in the order of [`kinds`](crate::kinds) (one line each there); kinds registered
//! at run time with [`register`] follow, in the order they were registered.

use std::sync::RwLock;

use crate::descriptor::{KindDescriptor, ParameterShape};
use crate::kinds::{BUILT_IN, replay};

/// The keys of a scenario file's `[[anomaly]]` block that are not a kind's parameters: no kind may take one.
pub const WINDOW_KEYS: &[&str] =
    &["kind", "start", "starts", "first_start", "count", "resting_time", "duration", "channels"];

static REGISTERED: RwLock<Vec<&'static KindDescriptor>> = RwLock::new(Vec::new());

/// Why a kind cannot be registered.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RegistryError {
    /// A kind of that name exists already.
    #[error("an anomaly kind named `{0}` is already registered")]
    DuplicateName(&'static str),
    /// The name is empty or has characters other than letters, digits, `_` and `-`.
    #[error("`{0}` cannot name an anomaly kind: a name is letters, digits, `_` and `-`")]
    InvalidName(&'static str),
    /// The kind lists a parameter key twice.
    #[error("anomaly kind `{kind}` lists the parameter `{key}` twice")]
    DuplicateKey {
        /// The kind.
        kind: &'static str,
        /// The key.
        key: &'static str,
    },
    /// A parameter key is one of the window's own keys ([`WINDOW_KEYS`]).
    #[error("anomaly kind `{kind}`: `{key}` is a key of every anomaly window, not a parameter a kind may take")]
    ReservedKey {
        /// The kind.
        kind: &'static str,
        /// The key.
        key: &'static str,
    },
    /// The magnitude's key is not a numeric parameter of the kind.
    #[error("anomaly kind `{kind}`: its magnitude `{key}` is not one of its numeric parameters")]
    MagnitudeKey {
        /// The kind.
        kind: &'static str,
        /// The key.
        key: &'static str,
    },
}

fn registered() -> std::sync::RwLockReadGuard<'static, Vec<&'static KindDescriptor>> {
    REGISTERED.read().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Every kind: the built-in ones, then those registered at run time.
pub fn kinds() -> Vec<&'static KindDescriptor> {
    BUILT_IN.iter().copied().chain(registered().iter().copied()).collect()
}

/// The kind named `name`.
pub fn find(name: &str) -> Option<&'static KindDescriptor> {
    BUILT_IN.iter().copied().find(|d| d.name == name).or_else(|| registered().iter().copied().find(|d| d.name == name))
}

/// The names of every kind, in order.
pub fn names() -> Vec<&'static str> {
    kinds().iter().map(|d| d.name).collect()
}

/// The names of the kinds that have a magnitude, in order (`--vary KIND` names them).
pub fn names_with_magnitude() -> Vec<&'static str> {
    kinds().iter().filter(|d| d.magnitude.is_some()).map(|d| d.name).collect()
}

/// The kind of a window that names none: the paper's replay.
pub fn default_kind() -> &'static KindDescriptor {
    &replay::DESCRIPTOR
}

/// Every kind's parameter keys, each once, in the order of the kinds.
pub fn parameter_keys() -> Vec<&'static str> {
    let mut keys: Vec<&'static str> = Vec::new();
    for kind in kinds() {
        for key in kind.keys() {
            if !keys.contains(&key) {
                keys.push(key);
            }
        }
    }
    keys
}

/// Adds a kind for the rest of the process: scenario files may name it, `--vary` and sweeps vary its magnitude,
/// figures shade its windows in its colour. Refused when the name is taken or the descriptor is inconsistent
/// (a key listed twice, a window's own key, a magnitude that is not one of its numeric parameters).
pub fn register(descriptor: &'static KindDescriptor) -> Result<(), RegistryError> {
    check(descriptor)?;
    let mut list = REGISTERED.write().unwrap_or_else(|poisoned| poisoned.into_inner());
    if BUILT_IN.iter().chain(list.iter()).any(|d| d.name == descriptor.name) {
        return Err(RegistryError::DuplicateName(descriptor.name));
    }
    list.push(descriptor);
    Ok(())
}

/// The checks of [`register`] short of the name's uniqueness (the built-in kinds pass them too).
fn check(descriptor: &'static KindDescriptor) -> Result<(), RegistryError> {
    let kind = descriptor.name;
    let valid_name = !kind.is_empty() && kind.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '-');
    if !valid_name {
        return Err(RegistryError::InvalidName(kind));
    }
    for (index, parameter) in descriptor.parameters.iter().enumerate() {
        let key = parameter.key;
        if WINDOW_KEYS.contains(&key) {
            return Err(RegistryError::ReservedKey { kind, key });
        }
        if descriptor.parameters[..index].iter().any(|p| p.key == key) {
            return Err(RegistryError::DuplicateKey { kind, key });
        }
    }
    if let Some(magnitude) = &descriptor.magnitude {
        let numeric = descriptor.parameter(magnitude.key).is_some_and(|p| p.shape != ParameterShape::Seed);
        if !numeric || !magnitude.harmless.is_finite() {
            return Err(RegistryError::MagnitudeKey { kind, key: magnitude.key });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::descriptor::{Colour, KindParameters, MagnitudeDescriptor, ParameterDescriptor, ParameterValue};

    #[test]
    fn the_built_in_kinds_are_consistent() {
        // (Another test registers a kind: only the built-in part of the list is fixed.)
        let names = names();
        assert_eq!(names[..BUILT_IN.len()], BUILT_IN.iter().map(|d| d.name).collect::<Vec<_>>()[..]);
        for (index, descriptor) in BUILT_IN.iter().enumerate() {
            check(descriptor).unwrap();
            assert!(!names[..index].contains(&descriptor.name), "{} listed twice", descriptor.name);
            assert_eq!(find(descriptor.name).map(|d| d.name), Some(descriptor.name));
            // Built from its defaults (and 0.5 for every key without one), the kind names itself, lists its
            // parameters under its keys and reports its magnitude under the descriptor's key.
            let values = descriptor
                .parameters
                .iter()
                .map(|p| {
                    let given = ParameterDescriptor { default: Some(p.default.unwrap_or(0.5)), ..*p };
                    (p.key, ParameterValue::default_of(&given).expect("a default"))
                })
                .collect();
            let kind = (descriptor.build)(&KindParameters::new(descriptor.name, values));
            assert_eq!(kind.name(), descriptor.name);
            assert_eq!(kind.descriptor().name, descriptor.name);
            let listed: Vec<String> = kind.parameters().into_iter().map(|(name, _)| name).collect();
            assert_eq!(listed, descriptor.keys().collect::<Vec<_>>(), "{}", descriptor.name);
            assert_eq!(kind.magnitude().map(|m| m.0), descriptor.magnitude.map(|m| m.key), "{}", descriptor.name);
            if let Some(magnitude) = descriptor.magnitude {
                let changed = kind.with_magnitude(magnitude.harmless).expect("a kind with a magnitude changes it");
                assert_eq!(changed.magnitude().map(|m| m.1), Some(magnitude.harmless));
            }
        }
        // Distinct colours, so a legend tells the kinds apart.
        for (index, descriptor) in BUILT_IN.iter().enumerate() {
            assert!(BUILT_IN[..index].iter().all(|d| d.colour != descriptor.colour), "{}", descriptor.name);
        }
        assert!(std::ptr::eq(default_kind(), &replay::DESCRIPTOR), "a window that names no kind replays");
    }

    #[test]
    fn inconsistent_or_duplicate_kinds_are_refused() {
        const KEY: ParameterDescriptor =
            ParameterDescriptor { key: "level", meaning: "", shape: ParameterShape::Positive, default: None };
        const START: ParameterDescriptor = ParameterDescriptor { key: "start", ..KEY };
        const SEED: ParameterDescriptor =
            ParameterDescriptor { key: "seed", meaning: "", shape: ParameterShape::Seed, default: Some(1.0) };
        fn build(_: &KindParameters) -> std::sync::Arc<dyn crate::AnomalyKind> {
            std::sync::Arc::new(crate::Hold)
        }
        const BASE: KindDescriptor = KindDescriptor {
            name: "registry-test",
            summary: "",
            parameters: &[KEY],
            magnitude: None,
            colour: Colour::rgb(1, 2, 3),
            build,
        };
        static HOLD_AGAIN: KindDescriptor = KindDescriptor { name: "hold", ..BASE };
        static SPACED: KindDescriptor = KindDescriptor { name: "two words", ..BASE };
        static TWICE: KindDescriptor = KindDescriptor { parameters: &[KEY, KEY], ..BASE };
        static RESERVED: KindDescriptor = KindDescriptor { parameters: &[KEY, START], ..BASE };
        const SEEDED: MagnitudeDescriptor =
            MagnitudeDescriptor { key: "seed", noun: "", harmless: 0.0, harmless_effect: "", zero_effect: None };
        static SEED_MAGNITUDE: KindDescriptor =
            KindDescriptor { parameters: &[KEY, SEED], magnitude: Some(SEEDED), ..BASE };
        static FINE: KindDescriptor = BASE;
        assert_eq!(register(&HOLD_AGAIN), Err(RegistryError::DuplicateName("hold")));
        assert_eq!(register(&SPACED), Err(RegistryError::InvalidName("two words")));
        assert_eq!(register(&TWICE), Err(RegistryError::DuplicateKey { kind: "registry-test", key: "level" }));
        assert_eq!(register(&RESERVED), Err(RegistryError::ReservedKey { kind: "registry-test", key: "start" }));
        assert_eq!(register(&SEED_MAGNITUDE), Err(RegistryError::MagnitudeKey { kind: "registry-test", key: "seed" }));
        assert!(find("registry-test").is_none());
        register(&FINE).unwrap();
        assert_eq!(find("registry-test").map(|d| d.colour), Some(Colour::rgb(1, 2, 3)));
        assert_eq!(names().last(), Some(&"registry-test"), "registered kinds follow the built-in ones");
        assert!(parameter_keys().contains(&"level"));
        assert_eq!(register(&FINE), Err(RegistryError::DuplicateName("registry-test")));
    }
}
