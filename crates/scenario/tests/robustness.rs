//! Mangled files are rejected with an error, never a panic: random edits of a valid file (lines deleted or doubled,
//! characters inserted or deleted) go through the whole validation.

use proptest::prelude::*;
use resilient_scenario::load_str;

const BASE: &str = include_str!("../../../scenarios/examples/third-order-arm.toml");

#[derive(Debug, Clone)]
enum Edit {
    DeleteLine(usize),
    DoubleLine(usize),
    Insert(usize, char),
    DeleteChar(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    let characters = prop_oneof![
        Just('['),
        Just(']'),
        Just('"'),
        Just('='),
        Just('('),
        Just(')'),
        Just('-'),
        Just('0'),
        Just('.'),
        Just(','),
        Just('x'),
        Just('\n'),
        Just('#'),
        Just('{'),
    ];
    prop_oneof![
        (0usize..200).prop_map(Edit::DeleteLine),
        (0usize..200).prop_map(Edit::DoubleLine),
        (0usize..4000, characters).prop_map(|(at, c)| Edit::Insert(at, c)),
        (0usize..4000).prop_map(Edit::DeleteChar),
    ]
}

fn apply(text: &str, edit: &Edit) -> String {
    let mut lines: Vec<&str> = text.lines().collect();
    match *edit {
        Edit::DeleteLine(k) => {
            if !lines.is_empty() {
                lines.remove(k % lines.len());
            }
            lines.join("\n")
        }
        Edit::DoubleLine(k) => {
            if !lines.is_empty() {
                let k = k % lines.len();
                lines.insert(k, lines[k]);
            }
            lines.join("\n")
        }
        Edit::Insert(at, c) => {
            let mut chars: Vec<char> = text.chars().collect();
            chars.insert(at % (chars.len() + 1), c);
            chars.into_iter().collect()
        }
        Edit::DeleteChar(at) => {
            let mut chars: Vec<char> = text.chars().collect();
            if !chars.is_empty() {
                chars.remove(at % chars.len());
            }
            chars.into_iter().collect()
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn edited_files_never_panic(edits in proptest::collection::vec(edit(), 1..4)) {
        let text = edits.iter().fold(BASE.to_string(), |text, e| apply(&text, e));
        match load_str(&text, "edited.toml") {
            Ok(file) => prop_assert!(!file.report().is_empty()),
            Err(error) => {
                let message = error.to_string();
                prop_assert!(message.starts_with("edited.toml"), "{message}");
                prop_assert!(!error.message.is_empty());
            }
        }
    }
}
