//! What a scenario name resolves to (`named`, `named_file`, `named_builtin`, `named_text`), and the text of
//! `resilient check` built from it.

use std::path::PathBuf;

use resilient_scenario::{NameError, named, named_builtin, named_file, named_text};

fn example(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/examples").join(name).display().to_string()
}

#[test]
fn a_files_text_is_the_file_without_a_path() {
    let path = example("first-order-chain.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let file = named_file(&path).unwrap();
    let from_text = named_text(&text, "<chain>").unwrap();
    assert_eq!(from_text.scenario.name(), "<chain>");
    assert_eq!(from_text.source.name, "<chain>");
    assert_eq!(from_text.source.file, None);
    assert_eq!(from_text.source.sha256, file.source.sha256, "the digest of the same bytes");
    assert_eq!(file.source.file.as_deref(), Some(path.as_str()));
    // The same system: the report differs only in the name it is given.
    assert_eq!(from_text.check_report("<chain>").replace("<chain>", &path), file.check_report(&path));
    // `named` tells a file by its name.
    assert_eq!(named(&path).unwrap().source, file.source);
}

#[test]
fn built_in_names_and_their_mistakes() {
    let baseline = named_builtin("paper:baseline").unwrap();
    assert_eq!(baseline.source.file, None);
    assert!(baseline.file.is_none() && baseline.warnings.is_empty());
    let report = baseline.check_report("paper:baseline");
    assert!(report.ends_with("\npaper:baseline is valid\n"), "{report}");
    match named_builtin("paper:basline") {
        Err(NameError::Unknown { suggestion, .. }) => assert_eq!(suggestion.as_deref(), Some("paper:baseline")),
        other => panic!("{other:?}"),
    }
    // A file is not a built-in name, and a built-in name is no file.
    assert!(matches!(named_builtin(&example("ring-of-ten.toml")), Err(NameError::Unknown { .. })));
    assert!(matches!(named_file("paper:baseline"), Err(NameError::File(_))));
}

#[test]
fn text_is_named_in_its_errors() {
    let error = named_text("[[subsystem]]\norder = 0\n", "<string>").unwrap_err().to_string();
    assert!(error.starts_with("<string>:"), "{error}");
}

#[test]
fn the_report_counts_the_warnings() {
    let text = std::fs::read_to_string(example("first-order-chain.toml")).unwrap().replace("gain = 2", "gain = 1");
    let rooms = named_text(&text, "rooms").unwrap();
    assert_eq!(rooms.warnings.len(), 1, "{:?}", rooms.warnings);
    assert!(rooms.check_report("rooms").ends_with("\nrooms is valid (1 warning)\n"));
}
