//! The parts of the `resilient` command that read user input without running anything, as a library so that the
//! fuzz targets and the property tests can call them directly: the parsers of flag values.

pub mod values;
