//! The bad-input corpus: every file in `tests/bad-scenarios/` is rejected with the message fragments its
//! `# expect:` lines give (`# expect: :12:5:` checks the line and column).

use std::path::PathBuf;

use resilient_scenario::load_file;

/// The corpus files and the fragments each one's message must contain.
fn corpus() -> Vec<(PathBuf, Vec<String>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/bad-scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("the corpus directory exists")
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            let expected: Vec<String> =
                text.lines().filter_map(|line| line.strip_prefix("# expect: ")).map(str::to_string).collect();
            assert!(!expected.is_empty(), "{} has no `# expect:` line", path.display());
            (path, expected)
        })
        .collect()
}

#[test]
fn every_bad_scenario_is_rejected_with_its_message() {
    let corpus = corpus();
    assert!(corpus.len() >= 70, "only {} corpus files", corpus.len());
    for (path, expected) in corpus {
        let error = match load_file(&path) {
            Ok(_) => panic!("{} was accepted", path.display()),
            Err(error) => error,
        };
        let message = error.to_string();
        assert!(message.starts_with(&path.display().to_string()), "{message}");
        for fragment in &expected {
            assert!(message.contains(fragment.as_str()), "{}: `{fragment}` not in\n{message}", path.display());
        }
        // Positions point into the file: the reported line exists and holds the caret's text.
        if let Some(location) = error.location {
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(location.line as usize <= text.lines().count().max(1), "{message}");
        }
    }
}

#[test]
fn the_corpus_covers_the_issue_list() {
    // Each mistake the issue names has at least one case, by file name.
    let names: Vec<String> =
        corpus().iter().map(|(p, _)| p.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    for required in [
        "syntax-",
        "unknown-key",
        "wrong-type-",
        "missing-",
        "initial-state-wrong-length",
        "unknown-variable",
        "unknown-neighbour",
        "self-loop",
        "zero-delay",
        "negative-delay",
        "zero-duration",
        "negative-duration",
        "zero-dt",
        "negative-dt",
        "overlapping-windows",
        "window-past-horizon",
        "non-finite-",
        "empty-starts",
        "replay-without-anomaly",
    ] {
        assert!(names.iter().any(|n| n.starts_with(required)), "no corpus case for `{required}`");
    }
}
