//! The arguments of every function and method, read from the Python objects they were given, in one place: the
//! functions take their arguments as Python objects and read each one here by its name, so that a value of the
//! wrong type (`"x"` or `True` for `dt=`, `5` for a scenario) is an [`ArgumentError::WrongType`] (a `TypeError`)
//! naming the argument and what it got, and an integer that the library's unsigned or 64-bit types cannot hold
//! (`max_memory=-10`) an [`ArgumentError::Negative`] or [`ArgumentError::TooLarge`] (a `ScenarioError`). The library
//! checks the ranges of the values read ([`crate::errors`] spells its errors).

use std::path::PathBuf;

use pyo3::exceptions::PyOverflowError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyString};

/// What an argument was given, for messages: `True (bool)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Got {
    /// Its `repr`, shortened to [`Got::LONGEST`] characters.
    pub repr: String,
    /// Its type's name (`bool`, `numpy.int64`).
    pub type_name: String,
}

impl Got {
    /// The longest `repr` a message shows.
    pub const LONGEST: usize = 60;

    /// What `value` is.
    pub fn of(value: &Bound<'_, PyAny>) -> Self {
        let repr = value.repr().map(|r| r.to_string()).unwrap_or_else(|_| "an object without a repr".to_string());
        let repr = if repr.chars().count() > Self::LONGEST {
            format!("{}…", repr.chars().take(Self::LONGEST - 1).collect::<String>())
        } else {
            repr
        };
        let kind = value.get_type();
        let name = kind.name().map(|n| n.to_string()).unwrap_or_else(|_| "?".to_string());
        let type_name = match kind.module().map(|m| m.to_string()) {
            Ok(module) if module != "builtins" => format!("{module}.{name}"),
            _ => name,
        };
        Self { repr, type_name }
    }
}

/// An argument that cannot be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ArgumentError {
    /// A value of the wrong type: `dt=True`, `omega=1`, `record=[1.5]`.
    WrongType {
        /// The argument (`dt`).
        name: &'static str,
        /// What it must be: `a number`.
        expected: &'static str,
        /// What it was given.
        got: Got,
    },
    /// A `scenario` that is none of a name, a path and a `Scenario`.
    Scenario {
        /// What it was given.
        got: Got,
    },
    /// A negative integer where the library takes a count or a size.
    Negative {
        /// The argument.
        name: &'static str,
        /// The integer, as Python prints it.
        value: String,
    },
    /// An integer above the largest the library's type holds.
    TooLarge {
        /// The argument.
        name: &'static str,
        /// The integer, as Python prints it.
        value: String,
        /// The largest.
        max: i128,
    },
    /// An integer below the smallest the library's type holds.
    TooSmall {
        /// The argument.
        name: &'static str,
        /// The integer, as Python prints it.
        value: String,
        /// The smallest.
        min: i128,
    },
}

impl ArgumentError {
    /// `value`, given for `name`, is not `expected`.
    pub fn wrong_type(name: &'static str, expected: &'static str, value: &Bound<'_, PyAny>) -> Self {
        ArgumentError::WrongType { name, expected, got: Got::of(value) }
    }
}

/// A value read from one Python argument.
pub trait FromArgument: Sized {
    /// What the argument must be, for messages: `a number`.
    const EXPECTED: &'static str;

    /// Reads the value given for the argument `name`.
    fn read(name: &'static str, value: &Bound<'_, PyAny>) -> Result<Self, ArgumentError>;
}

/// A Python `bool` or a numpy one: never a number here, although Python's `bool` is an `int`.
fn is_bool(value: &Bound<'_, PyAny>) -> bool {
    if value.is_instance_of::<PyBool>() {
        return true;
    }
    let kind = value.get_type();
    kind.module().is_ok_and(|m| m == "numpy")
        && kind.name().is_ok_and(|n| matches!(n.to_string().as_str(), "bool" | "bool_"))
}

impl FromArgument for f64 {
    const EXPECTED: &'static str = "a number";

    /// An `int` or a `float` (or what has `__float__`, as numpy's numbers), not a `bool`.
    fn read(name: &'static str, value: &Bound<'_, PyAny>) -> Result<Self, ArgumentError> {
        let wrong = || ArgumentError::wrong_type(name, Self::EXPECTED, value);
        if is_bool(value) || value.is_instance_of::<PyString>() || value.is_instance_of::<PyBytes>() {
            return Err(wrong());
        }
        value.extract::<f64>().map_err(|_| wrong())
    }
}

/// An integer of the range `min..=max` (an `int`, or what has `__index__`, as numpy's integers; not a `bool` or a
/// `float`), as an `i128`.
fn integer(name: &'static str, value: &Bound<'_, PyAny>, min: i128, max: i128) -> Result<i128, ArgumentError> {
    let wrong = || ArgumentError::wrong_type(name, "a whole number (an int)", value);
    if is_bool(value) {
        return Err(wrong());
    }
    let text = || value.str().map(|s| s.to_string()).unwrap_or_default();
    let read = match value.extract::<i128>() {
        Ok(read) => read,
        Err(error) if error.is_instance_of::<PyOverflowError>(value.py()) => {
            return Err(if value.lt(0).unwrap_or(false) {
                if min == 0 {
                    ArgumentError::Negative { name, value: text() }
                } else {
                    ArgumentError::TooSmall { name, value: text(), min }
                }
            } else {
                ArgumentError::TooLarge { name, value: text(), max }
            });
        }
        Err(_) => return Err(wrong()),
    };
    if read < min {
        Err(if min == 0 {
            ArgumentError::Negative { name, value: read.to_string() }
        } else {
            ArgumentError::TooSmall { name, value: read.to_string(), min }
        })
    } else if read > max {
        Err(ArgumentError::TooLarge { name, value: read.to_string(), max })
    } else {
        Ok(read)
    }
}

macro_rules! integers {
    ($($kind:ty),*) => {$(
        impl FromArgument for $kind {
            const EXPECTED: &'static str = "a whole number (an int)";

            fn read(name: &'static str, value: &Bound<'_, PyAny>) -> Result<Self, ArgumentError> {
                let read = integer(name, value, <$kind>::MIN as i128, <$kind>::MAX as i128)?;
                Ok(<$kind>::try_from(read).expect("in the range checked"))
            }
        }
    )*};
}

integers!(u64, usize, i64);

impl FromArgument for String {
    const EXPECTED: &'static str = "a str";

    fn read(name: &'static str, value: &Bound<'_, PyAny>) -> Result<Self, ArgumentError> {
        value
            .cast::<PyString>()
            .ok()
            .and_then(|text| text.to_cow().ok().map(|text| text.into_owned()))
            .ok_or_else(|| ArgumentError::wrong_type(name, Self::EXPECTED, value))
    }
}

impl FromArgument for bool {
    const EXPECTED: &'static str = "True or False";

    fn read(name: &'static str, value: &Bound<'_, PyAny>) -> Result<Self, ArgumentError> {
        if !is_bool(value) {
            return Err(ArgumentError::wrong_type(name, Self::EXPECTED, value));
        }
        value.extract::<bool>().map_err(|_| ArgumentError::wrong_type(name, Self::EXPECTED, value))
    }
}

impl FromArgument for PathBuf {
    const EXPECTED: &'static str = "a path (a str or an os.PathLike)";

    fn read(name: &'static str, value: &Bound<'_, PyAny>) -> Result<Self, ArgumentError> {
        value.extract::<PathBuf>().map_err(|_| ArgumentError::wrong_type(name, Self::EXPECTED, value))
    }
}

/// Reads the argument `name`, `None` when it was not given (or given as `None`).
pub fn optional<T: FromArgument>(
    name: &'static str,
    value: &Option<Bound<'_, PyAny>>,
) -> Result<Option<T>, ArgumentError> {
    value.as_ref().map(|value| T::read(name, value)).transpose()
}

/// The items of `value` when it is a list, a tuple or another iterable that is not a `str` or `bytes`.
pub fn items<'py>(value: &Bound<'py, PyAny>) -> Option<Vec<Bound<'py, PyAny>>> {
    if value.is_instance_of::<PyString>() || value.is_instance_of::<PyBytes>() {
        return None;
    }
    value.try_iter().ok()?.collect::<PyResult<Vec<_>>>().ok()
}

/// The items of `value`, each read as `T`; a value that is not a list of them is `expected`, named by `name`
/// (a number out of range is named as itself).
pub fn list_of<T: FromArgument>(
    name: &'static str,
    expected: &'static str,
    value: &Bound<'_, PyAny>,
) -> Result<Vec<T>, ArgumentError> {
    let items = items(value).ok_or_else(|| ArgumentError::wrong_type(name, expected, value))?;
    list_from(name, expected, value, &items)
}

/// [`list_of`] for the `items` already taken from `value` (an iterator gives its items once).
pub fn list_from<T: FromArgument>(
    name: &'static str,
    expected: &'static str,
    value: &Bound<'_, PyAny>,
    items: &[Bound<'_, PyAny>],
) -> Result<Vec<T>, ArgumentError> {
    items
        .iter()
        .map(|item| {
            T::read(name, item).map_err(|error| match error {
                ArgumentError::WrongType { .. } => ArgumentError::wrong_type(name, expected, value),
                other => other,
            })
        })
        .collect()
}
