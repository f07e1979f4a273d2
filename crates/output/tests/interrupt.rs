//! What the signal handler does when a write is in progress: `remove_temporaries` removes the temporary, the final
//! file never appears, and no new temporary or output directory can be created. Alone in its test binary: after the
//! call the registries stay locked for good, as the process is meant to exit.

use std::sync::mpsc;

use resilient_output::{remove_temporaries, write_atomic, write_atomic_with};

#[test]
fn an_interruption_during_a_write_leaves_neither_the_file_nor_its_temporary() {
    let dir = std::env::temp_dir().join(format!("resilient-output-interrupt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // An output directory this process creates and leaves empty is removed too; one with files stays.
    let empty = dir.join("empty/run");
    resilient_output::prepare_directory(&empty, false).unwrap();
    let done = dir.join("done.csv");
    write_atomic(&done, b"complete\n").unwrap();
    let path = dir.join("table.csv");
    let (started, wait_started) = mpsc::channel();
    let (resume, wait_resume) = mpsc::channel::<()>();
    let target = path.clone();
    let (finished, wait_finished) = mpsc::channel();
    std::thread::spawn(move || {
        let result = write_atomic_with(&target, |out| {
            out.write_all(b"half of a table")?;
            out.flush()?;
            started.send(()).unwrap();
            let _ = wait_resume.recv();
            out.write_all(b" and the rest\n")
        });
        // Not reached: the registry stays locked after `remove_temporaries`, as the process exits then.
        let _ = finished.send(result.is_ok());
    });
    wait_started.recv().unwrap();
    let names = |dir: &std::path::Path| -> Vec<String> {
        let mut names: Vec<String> =
            std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        names.sort();
        names
    };
    assert_eq!(names(&dir).len(), 3, "the finished file, the empty directory and the temporary: {:?}", names(&dir));
    let before = names(&dir);
    assert!(before.contains(&"done.csv".to_string()) && before.contains(&"empty".to_string()), "{before:?}");
    assert!(before.iter().any(|n| n.starts_with(".table.csv.tmp-")), "{before:?}");
    assert_eq!(remove_temporaries(), 1);
    assert_eq!(names(&dir), ["done.csv"], "the temporary and the empty directories are gone");
    resume.send(()).unwrap();
    // An output directory prepared after the call is never created: its registration waits for the lock the call
    // keeps, and the directory is made only under it.
    let late = dir.join("late/run");
    let (prepared, wait_prepared) = mpsc::channel();
    let target = late.clone();
    std::thread::spawn(move || {
        let _ = resilient_output::prepare_directory(&target, false);
        let _ = prepared.send(());
    });
    // The writer's rename finds no temporary; nothing else appears.
    std::thread::sleep(std::time::Duration::from_millis(200));
    assert!(wait_finished.try_recv().is_err(), "the writer is held at the registry");
    assert!(wait_prepared.try_recv().is_err() && !late.exists(), "the late directory is held at its registration");
    assert_eq!(names(&dir), ["done.csv"]);
    assert!(!path.exists());
    assert_eq!(std::fs::read(&done).unwrap(), b"complete\n");
    std::fs::remove_dir_all(&dir).unwrap();
}
