//! Resumable sweeps and maps: the journal in the output directory (`resilient_experiments::sweep::journal`), what
//! `--out`, `--force` and `--resume` do with a directory that holds one, and its removal once the outputs are
//! written.

use std::path::{Path, PathBuf};

use resilient_experiments::sweep::journal::{self, JOURNAL, Journal, JournalContents, JournalError, SweepIdentity};
use resilient_experiments::sweep::{RunRecord, SweepPlan};
use resilient_output::{MANIFEST_JSON, Manifest, OutputError, check_directory, remove_stale_temporaries};

use crate::cli::ResumableOutput;
use crate::commands::begin_outputs;
use crate::failure::{self, Failure, input, run as run_failure};

/// The key of a sweep's or map's identity in its manifest's settings.
pub const IDENTITY_KEY: &str = "identity";

/// A sweep or map about to run in its output directory, with the runs a journal there already holds.
pub struct Resumable {
    dir: PathBuf,
    force: bool,
    /// `--resume` was given.
    resuming: bool,
    identity: SweepIdentity,
    /// The journal read back, when continuing one.
    contents: Option<JournalContents>,
    /// What to tell the user before the runs.
    note: Option<String>,
}

/// What the output directory asks for.
pub enum Prepared {
    /// Runs to do (perhaps none).
    Run(Box<Resumable>),
    /// `--resume` on a directory that holds this sweep's outputs, finished: nothing to do.
    Finished(String),
}

impl Resumable {
    /// Checks the output directory before anything runs. With `--out`: a journal there is refused (naming
    /// `--resume`) unless `--force` starts over; any other non-empty directory needs `--force`. With `--resume`: the
    /// journal there is read and checked against `identity` and `plan`; a directory without one is started afresh
    /// when it is empty or absent, reported finished when its manifest is this sweep's, and refused otherwise.
    pub fn prepare(output: &ResumableOutput, plan: &SweepPlan, identity: SweepIdentity) -> Result<Prepared, Failure> {
        let dir = output.directory().to_path_buf();
        let path = dir.join(JOURNAL);
        let mut resumable = Resumable {
            dir,
            force: output.force,
            resuming: output.resume.is_some(),
            identity,
            contents: None,
            note: None,
        };
        let shown = resumable.dir.display().to_string();
        if output.resume.is_none() {
            if path.is_file() && !output.force {
                let what = journal::read(&path)
                    .ok()
                    .and_then(|c| c.identity.as_ref().map(|i| (c.records.len(), i.runs().len(), i.sweep.clone())))
                    .map(|(done, runs, sweep)| format!(" `{sweep}` ({done} of {runs} runs done)"))
                    .unwrap_or_default();
                return Err(input(format!(
                    "output directory {shown} holds the journal ({JOURNAL}) of the unfinished run{what}; continue it \
                     with --resume {shown} instead of --out, or pass --force to start over"
                )));
            }
            check_directory(&resumable.dir, output.force).map_err(failure::output)?;
            return Ok(Prepared::Run(Box::new(resumable)));
        }
        if path.is_file() {
            let contents = journal::read(&path).map_err(input)?;
            contents.check(&path, plan, &resumable.identity).map_err(input)?;
            let runs = resumable.identity.runs().len();
            let mut note = match contents.identity {
                Some(_) => format!(
                    "resuming {shown}: {} of {runs} runs done ({JOURNAL}), {} to run",
                    contents.records.len(),
                    runs - contents.records.len()
                ),
                None => format!("resuming {shown}: its journal holds no finished run yet"),
            };
            if let Some(torn) = contents.torn {
                note.push_str(&format!(
                    "; a torn last record (line {}, {} bytes at byte {}) was dropped: its run runs again",
                    torn.line, torn.bytes, torn.offset
                ));
            }
            resumable.note = Some(note);
            resumable.contents = Some(contents);
            return Ok(Prepared::Run(Box::new(resumable)));
        }
        if let Some(finished) = finished_identity(&resumable.dir) {
            let manifest = resumable.dir.join(MANIFEST_JSON);
            let differs = finished.differences(&resumable.identity);
            if differs.is_empty() {
                return Ok(Prepared::Finished(format!(
                    "{shown} holds this run, finished ({}): nothing to resume",
                    manifest.display()
                )));
            }
            return Err(input(format!(
                "{} is the manifest of another finished run ({}): its run is {}, this one is {}; resume into another \
                 directory",
                manifest.display(),
                differs.join(", "),
                finished.describe(),
                resumable.identity.describe()
            )));
        }
        match check_directory(&resumable.dir, false) {
            Err(OutputError::Exists(_)) => Err(input(format!(
                "--resume {shown}: the directory holds files but no journal ({JOURNAL}) of an interrupted run, so \
                 there is nothing to resume; use --out for a new run"
            ))),
            Err(error) => Err(failure::output(error)),
            Ok(()) => {
                resumable.note = Some(format!("resuming {shown}: no journal there yet, so the run starts afresh"));
                Ok(Prepared::Run(Box::new(resumable)))
            }
        }
    }

    /// What to tell the user before the runs (resuming, and how far the journal got), if anything.
    pub fn note(&self) -> Option<&str> {
        self.note.as_deref()
    }

    /// The runs of `runs` that the journal does not hold, in order.
    pub fn remaining(&self, runs: &[usize]) -> Vec<usize> {
        match &self.contents {
            Some(contents) if contents.identity.is_some() => {
                let done: std::collections::HashSet<usize> = contents.records.iter().map(|r| r.run).collect();
                runs.iter().copied().filter(|r| !done.contains(r)).collect()
            }
            _ => runs.to_vec(),
        }
    }

    /// The number of runs taken from the journal.
    pub fn resumed(&self) -> usize {
        self.contents.as_ref().map_or(0, |c| c.records.len())
    }

    /// Every run's record, in run order: the journal's and `new` ones.
    pub fn all_records(&mut self, new: Vec<RunRecord>) -> Vec<RunRecord> {
        let mut records = self.contents.take().map(|c| c.records).unwrap_or_default();
        records.extend(new);
        records.sort_by_key(|r| r.run);
        records
    }

    /// Opens the journal for the runs: continues the one read, or creates the output directory and a new journal
    /// (replacing an earlier run's outputs with `--force`). From here on an interrupt leaves the journal, and says
    /// how to resume it.
    pub fn open(&self) -> Result<Journal, Failure> {
        let path = self.dir.join(JOURNAL);
        let opened = match &self.contents {
            Some(contents) => Journal::resume(&path, contents, &self.identity),
            None => {
                begin_outputs(&self.dir, self.force)?;
                Journal::create(&path, &self.identity)
            }
        };
        let journal = opened.map_err(|error| match error {
            JournalError::Busy { .. } => input(error),
            error => run_failure(error),
        })?;
        crate::signals::note_on_interrupt(format!(
            "the finished runs are kept in {}: run the same command with --resume {} to continue",
            path.display(),
            self.dir.display()
        ));
        Ok(journal)
    }

    /// Makes the directory ready for the outputs (it was checked before the runs, and holds the journal now): an
    /// earlier set of outputs there, as its manifest lists them, and the temporaries of a killed run are removed
    /// first.
    pub fn begin_outputs(&self) -> Result<(), Failure> {
        begin_outputs(&self.dir, true)?;
        if self.resuming {
            // A run killed while it wrote its outputs left their temporaries.
            remove_stale_temporaries(&self.dir).map_err(failure::output)?;
        }
        Ok(())
    }

    /// After the outputs and the manifest are written: the journal is removed (a directory with a journal is an
    /// unfinished run). A journal that cannot be removed is a warning: the outputs are complete.
    pub fn finish(&self) {
        let path = self.dir.join(JOURNAL);
        if let Err(error) = std::fs::remove_file(&path)
            && error.kind() != std::io::ErrorKind::NotFound
        {
            eprintln!("warning: {}: {error}; the outputs are complete, the journal can be deleted", path.display());
        }
    }
}

/// What decides a run's results besides its sweep's definition, for [`SweepIdentity::new`]: every resolved setting
/// of the base scenario (as the manifest records them) and the SHA-256 of the base scenario's file, if any. The
/// scenario's name is left out: for a file it is the path as typed, which a resumed run may spell differently.
pub fn decisive_settings(base: &resilient_simulation::Scenario, base_sha256: Option<&str>) -> serde_json::Value {
    let mut settings = resilient_output::scenario_settings(base);
    if let Some(map) = settings.as_object_mut() {
        map.remove("scenario");
    }
    serde_json::json!({ "base": settings, "base_sha256": base_sha256 })
}

/// The identity recorded in the manifest of a finished sweep or map in `dir`, if it holds one.
fn finished_identity(dir: &Path) -> Option<SweepIdentity> {
    let text = std::fs::read_to_string(dir.join(MANIFEST_JSON)).ok()?;
    let manifest: Manifest = serde_json::from_str(&text).ok()?;
    serde_json::from_value(manifest.settings.get(IDENTITY_KEY)?.clone()).ok()
}
