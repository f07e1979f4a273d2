//! A scenario's name as a figure's title names it.

/// A scenario as a figure's title names it: a scenario file by its file name (the path it was given by can be
/// longer than the title's width, and says nothing of the run), any other name as it is (`paper:baseline`,
/// `network:ring:20`).
pub fn scenario(name: &str) -> String {
    match std::path::Path::new(name).file_name() {
        Some(file) if name.ends_with(".toml") => file.to_string_lossy().into_owned(),
        _ => name.to_string(),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_file_by_its_name_anything_else_as_it_is() {
        assert_eq!(super::scenario("/work/scenarios/examples/third-order-arm.toml"), "third-order-arm.toml");
        assert_eq!(super::scenario("arm.toml"), "arm.toml");
        assert_eq!(super::scenario("paper:bounded-duration"), "paper:bounded-duration");
        assert_eq!(super::scenario("network:ring:20:attacked=0.5"), "network:ring:20:attacked=0.5");
    }
}
