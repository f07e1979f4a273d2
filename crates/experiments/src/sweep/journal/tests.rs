use super::format::line;
use super::*;
use crate::sweep::{from_text, records_csv, run_sweep};
use std::time::Instant;

use resilient_test_support::temp::TempDir;

/// A sweep of 6 quick runs (3 durations × 2 delays at a 0.3 s horizon) and its plan.
fn plan() -> SweepPlan {
    let text = "base = \"paper:bounded-duration\"\n[settings]\nhorizon = 0.3\ndt = 0.01\n\
                [grid]\nduration = [0.2, 0.3, 0.4]\ndelay = [0.1, 0.18]\n";
    from_text(text, "test.toml", None).unwrap().plan
}

fn identity(plan: &SweepPlan, shard: Option<Shard>) -> SweepIdentity {
    let settings = serde_json::json!({ "horizon": 0.3 });
    SweepIdentity::new(plan, "test.toml".into(), "0123456789abcdef".into(), &settings, shard)
}

/// A temporary directory for a journal, removed when dropped.
struct Scratch(TempDir);

impl Scratch {
    fn new(name: &str) -> Self {
        Scratch(TempDir::created(&format!("journal-{name}")))
    }

    fn journal(&self) -> PathBuf {
        self.0.join(JOURNAL)
    }
}

/// Every field of two records, `f64`s compared by their bits.
fn same(a: &RunRecord, b: &RunRecord) -> bool {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    a.run == b.run
        && same_point(&a.point, &b.point)
        && a.converged == b.converged
        && a.diverged_at.map(f64::to_bits) == b.diverged_at.map(f64::to_bits)
        && a.diverged_state == b.diverged_state
        && a.end_time.to_bits() == b.end_time.to_bits()
        && a.max_abs_state.to_bits() == b.max_abs_state.to_bits()
        && a.tail_error.map(f64::to_bits) == b.tail_error.map(f64::to_bits)
        && bits(&a.mse) == bits(&b.mse)
        && a.steps == b.steps
}

/// The plan's runs, run.
fn records(plan: &SweepPlan) -> Vec<RunRecord> {
    run_sweep(plan, &(0..plan.len()).collect::<Vec<_>>(), &()).unwrap()
}

/// A journal of `records` at `path`, read back as bytes.
fn written(path: &Path, identity: &SweepIdentity, records: &[RunRecord]) -> Vec<u8> {
    let journal = Journal::create(path, identity).unwrap();
    for record in records {
        journal.append(record).unwrap();
    }
    journal.sync().unwrap();
    std::fs::read(path).unwrap()
}

#[test]
fn every_value_comes_back_bit_for_bit() {
    let plan = plan();
    let scratch = Scratch::new("roundtrip");
    let mut records = records(&plan);
    // Values a run does not produce, but a record must carry exactly: −0, a NaN with a payload, ±∞, the smallest
    // subnormal, a state name with quotes, a newline and non-ASCII text.
    let odd = &mut records[1];
    odd.max_abs_state = -0.0;
    odd.diverged_at = Some(f64::from_bits(0x7ff8_0000_dead_beef));
    odd.tail_error = Some(f64::NEG_INFINITY);
    odd.mse[0] = 5e-324;
    odd.mse[1] = f64::INFINITY;
    odd.diverged_state = Some("x\"3,1\"\n λ̂ ".into());
    let identity = identity(&plan, None);
    written(&scratch.journal(), &identity, &records);
    let contents = read(&scratch.journal()).unwrap();
    assert_eq!(contents.identity.as_ref(), Some(&identity));
    assert_eq!(contents.torn, None);
    assert_eq!(contents.records.len(), records.len());
    for (a, b) in contents.records.iter().zip(&records) {
        assert!(same(a, b), "{a:?}\n{b:?}");
    }
    assert!(contents.missing().is_empty());
    contents.check(&scratch.journal(), &plan, &identity).unwrap();
    // The table written from the journal is the table of the runs.
    assert_eq!(records_csv(&plan, &contents.records).to_csv(), records_csv(&plan, &records).to_csv());
    // One line per record after the header, each ending in a space and 16 hex digits.
    let text = std::fs::read_to_string(scratch.journal()).unwrap();
    assert_eq!(text.lines().count(), 1 + records.len());
    for line in text.lines() {
        let check = &line[line.len() - 16..];
        assert!(check.bytes().all(|b| b.is_ascii_hexdigit()) && line.as_bytes()[line.len() - 17] == b' ', "{line}");
    }
}

#[test]
fn a_torn_last_record_is_dropped_wherever_it_was_cut_and_resuming_cuts_it_off() {
    let plan = plan();
    let scratch = Scratch::new("torn");
    let records = records(&plan);
    let identity = identity(&plan, None);
    let bytes = written(&scratch.journal(), &identity, &records[..4]);
    let last_start = bytes[..bytes.len() - 1].iter().rposition(|&b| b == b'\n').unwrap() + 1;
    // Cut anywhere inside the last line (also just before its newline), or damage one of its bytes.
    for cut in last_start + 1..bytes.len() {
        for damaged in [false, true] {
            let mut torn = if damaged { bytes.clone() } else { bytes[..cut].to_vec() };
            if damaged {
                torn[cut - 1] ^= 0x01;
            }
            std::fs::write(scratch.journal(), &torn).unwrap();
            let contents = read(&scratch.journal()).unwrap();
            assert_eq!(contents.records.len(), 3, "cut at {cut}, damaged {damaged}");
            let tail = contents.torn.expect("the torn line is reported");
            assert_eq!((tail.line, tail.offset, tail.bytes), (5, last_start as u64, (torn.len() - last_start) as u64));
            assert_eq!(contents.missing(), vec![3, 4, 5], "the torn record's run runs again");
        }
    }
    // Resuming cuts the torn line off before appending: the journal is whole again.
    std::fs::write(scratch.journal(), &bytes[..bytes.len() - 7]).unwrap();
    let contents = read(&scratch.journal()).unwrap();
    let journal = Journal::resume(&scratch.journal(), &contents, &identity).unwrap();
    for record in &records[3..] {
        journal.append(record).unwrap();
    }
    drop(journal);
    let resumed = read(&scratch.journal()).unwrap();
    assert_eq!((resumed.records.len(), resumed.torn), (6, None));
    assert!(resumed.missing().is_empty());
    assert_eq!(std::fs::read(scratch.journal()).unwrap(), written(&scratch.journal(), &identity, &records));
}

#[test]
fn a_damaged_record_before_the_last_is_refused_with_its_line_and_offset() {
    let plan = plan();
    let scratch = Scratch::new("damaged");
    let identity = identity(&plan, None);
    let bytes = written(&scratch.journal(), &identity, &records(&plan));
    let starts: Vec<usize> =
        std::iter::once(0).chain(bytes.iter().enumerate().filter(|b| *b.1 == b'\n').map(|(k, _)| k + 1)).collect();
    // Line 3 (the second record): every byte flipped in turn, its newline too.
    let (line, start, end) = (3, starts[2], starts[3]);
    for position in start..end {
        let mut damaged = bytes.clone();
        damaged[position] ^= 0x20;
        std::fs::write(scratch.journal(), &damaged).unwrap();
        match read(&scratch.journal()) {
            Err(JournalError::Damaged { line: l, offset, intact, ref reason, .. }) => {
                assert_eq!((l, offset, intact), (line, start as u64, 1), "byte {position}: {reason}");
            }
            other => panic!("byte {position}: {other:?}"),
        }
    }
    // The message says where to cut to keep the intact records.
    let mut damaged = bytes.clone();
    damaged[start + 3] ^= 0x01;
    std::fs::write(scratch.journal(), &damaged).unwrap();
    let message = read(&scratch.journal()).unwrap_err().to_string();
    assert!(message.contains(&format!("line 3 (byte {start}): the line fails its check")), "{message}");
    assert!(message.contains(&format!("to keep the 1 records before it, cut the file there: `truncate -s {start}")));
    // A damaged header with records after it is refused too; a torn header alone is an empty journal.
    let mut header = bytes.clone();
    header[5] ^= 0x01;
    std::fs::write(scratch.journal(), &header).unwrap();
    assert!(matches!(read(&scratch.journal()), Err(JournalError::Damaged { line: 1, offset: 0, .. })));
    std::fs::write(scratch.journal(), &bytes[..starts[1] - 3]).unwrap();
    let contents = read(&scratch.journal()).unwrap();
    assert_eq!((contents.identity, contents.records.len()), (None, 0));
    assert_eq!(contents.torn.map(|t| t.line), Some(1));
}

#[test]
fn records_that_cannot_be_of_the_sweep_are_refused() {
    let plan = plan();
    let scratch = Scratch::new("foreign");
    let records = records(&plan);
    let shard = Shard { index: 2, count: 3 };
    let identity = identity(&plan, Some(shard));
    // Run 0 is not a run of shard 2/3; run 1 twice; a run beyond the sweep; a record with too few MSE values.
    let mut short = records[4].clone();
    short.mse.pop();
    let mut beyond = records[1].clone();
    beyond.run = 7;
    for (bad, fragment) in [
        (vec![records[1].clone(), records[0].clone()], "line 3 (byte "),
        (vec![records[1].clone(), records[4].clone(), records[1].clone()], "run 1 is recorded twice (first on line 2)"),
        (vec![beyond], "run 7 is beyond the sweep's 6 runs"),
        (vec![short], "run 4 has 3 MSE values for 4 subsystems"),
    ] {
        // A good record after the bad one: the bad one is not the last line.
        let mut lines = bad;
        lines.push(records[4].clone());
        written(&scratch.journal(), &identity, &lines);
        let message = read(&scratch.journal()).unwrap_err().to_string();
        assert!(message.contains(fragment), "{fragment}: {message}");
    }
    written(&scratch.journal(), &identity, &[records[1].clone(), records[0].clone(), records[4].clone()]);
    assert!(read(&scratch.journal()).unwrap_err().to_string().contains("run 0 is not a run of shard 2/3"));
    // The records of the shard, one missing.
    written(&scratch.journal(), &identity, &[records[4].clone()]);
    assert_eq!(read(&scratch.journal()).unwrap().missing(), vec![1]);
}

#[test]
fn a_journal_of_another_sweep_is_refused_with_both_descriptions() {
    let plan = plan();
    let scratch = Scratch::new("other");
    let ours = identity(&plan, Some(Shard { index: 1, count: 2 }));
    let mut theirs = ours.clone();
    theirs.sweep = "other.toml".into();
    theirs.fingerprint = "fedcba9876543210".into();
    theirs.shard = Some(Shard { index: 2, count: 2 });
    written(&scratch.journal(), &theirs, &[]);
    let contents = read(&scratch.journal()).unwrap();
    let error = contents.check(&scratch.journal(), &plan, &ours).unwrap_err();
    let message = error.to_string();
    assert!(matches!(&error, JournalError::OtherSweep { differs, .. } if differs == &["fingerprint", "shard"]));
    assert!(message.contains("is the journal of another sweep (fingerprint, shard)"), "{message}");
    assert!(message.contains("the journal's is `other.toml` (fingerprint fedcba9876543210, version"), "{message}");
    assert!(message.contains("shard 2/2 of 6 runs)"), "{message}");
    assert!(message.contains("this one is `test.toml` (fingerprint 0123456789abcdef"), "{message}");
    // Another version or other settings are another sweep too; the name alone is not.
    let mut older = ours.clone();
    older.version = "0.0.1".into();
    assert_eq!(ours.differences(&older), vec!["version"]);
    let mut other_settings = ours.clone();
    other_settings.settings = sha256_hex(b"dt = 0.02");
    assert_eq!(ours.differences(&other_settings), vec!["settings"]);
    let mut renamed = ours.clone();
    renamed.sweep = "moved/test.toml".into();
    assert!(ours.differences(&renamed).is_empty());
    // A record whose parameters are not its run's in this plan.
    let identity = identity(&plan, None);
    let mut moved = records(&plan)[2].clone();
    moved.point.duration = Some(0.25);
    written(&scratch.journal(), &identity, &[moved]);
    let message =
        read(&scratch.journal()).unwrap().check(&scratch.journal(), &plan, &identity).unwrap_err().to_string();
    assert!(message.contains("line 2 (byte "), "{message}");
    assert!(message.contains("run 2 has the parameters (duration = 0.25, delay = 0.1) where this sweep's run 2 has (duration = 0.3, delay = 0.1)"), "{message}");
    // Not a journal at all.
    std::fs::write(scratch.journal(), line(b"{\"format\":\"resilient-journal/9\"}")).unwrap();
    assert!(read(&scratch.journal()).unwrap_err().to_string().contains("not a sweep journal"));
}

#[cfg(unix)]
#[test]
fn one_journal_takes_one_writer_at_a_time() {
    let plan = plan();
    let scratch = Scratch::new("lock");
    let identity = identity(&plan, None);
    let record = &records(&plan)[0];
    let first = Journal::create(&scratch.journal(), &identity).unwrap();
    first.append(record).unwrap();
    // Neither a new journal nor a resumed one while the first is open; the first's record is left alone.
    assert!(matches!(Journal::create(&scratch.journal(), &identity), Err(JournalError::Busy { .. })));
    let contents = read(&scratch.journal()).unwrap();
    assert!(matches!(Journal::resume(&scratch.journal(), &contents, &identity), Err(JournalError::Busy { .. })));
    assert_eq!(read(&scratch.journal()).unwrap().records.len(), 1);
    drop(first);
    let again = Journal::resume(&scratch.journal(), &contents, &identity).unwrap();
    again.append(&records(&plan)[1]).unwrap();
    assert_eq!(read(&scratch.journal()).unwrap().records.len(), 2);
}

#[test]
fn records_are_synced_in_batches_and_a_failed_write_stops_the_sweep() {
    let plan = plan();
    let scratch = Scratch::new("sync");
    let records = records(&plan);
    let journal = Journal::create(&scratch.journal(), &identity(&plan, None)).unwrap();
    // The count rule alone (the last sync is made to look recent whatever the machine's speed), then the interval.
    journal.state.lock().unwrap().last_sync = Instant::now() + Duration::from_secs(3600);
    for k in 1..=SYNC_RECORDS + 3 {
        journal.append(&records[k % records.len()]).unwrap();
        assert_eq!(journal.state.lock().unwrap().unsynced, k % SYNC_RECORDS, "after {k} records");
    }
    journal.state.lock().unwrap().last_sync = Instant::now().checked_sub(SYNC_INTERVAL).unwrap();
    journal.append(&records[0]).unwrap();
    assert_eq!(journal.state.lock().unwrap().unsynced, 0, "a record after the interval syncs");
    let text = std::fs::read_to_string(scratch.journal()).unwrap();
    assert_eq!(text.lines().count(), 1 + SYNC_RECORDS + 4, "every record is in the file, synced or not");
    // A journal whose file cannot be written: the first failure stops the sweep and is kept.
    std::fs::write(scratch.0.join("read-only"), b"").unwrap();
    let file = File::open(scratch.0.join("read-only")).unwrap();
    let broken = Journal::writer(&scratch.0.join("read-only"), file, 0);
    let journaled = Journaled::new(&broken, &());
    assert!(!journaled.cancelled());
    // On one worker: run 0 finishes, its record fails, and no further run starts.
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let result = pool.install(|| run_sweep(&plan, &[0, 1, 2, 3, 4, 5], &journaled));
    assert!(journaled.cancelled());
    assert!(matches!(result, Err(crate::sweep::SweepError::Cancelled)), "{result:?}");
    assert!(matches!(journaled.failure(), Some(JournalError::Io { .. })));
    assert!(broken.append(&records[0]).is_err(), "nothing is appended after a failure");
    assert_eq!(std::fs::read(scratch.0.join("read-only")).unwrap(), b"");
}
