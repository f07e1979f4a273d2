//! The paper reproduced: the [`Evidence`] of the case study gathered first, then the claims of Section V checked
//! against it.

use crate::ReportError;
use crate::claims::{Claim, claims};
use crate::evidence::Evidence;
use crate::settings::ReportSettings;

/// Everything the report says, before it is written: the evidence and the claims checked against it.
#[derive(Debug, Clone)]
pub struct PaperReport {
    /// The runs, the bounds and the threshold searches.
    pub evidence: Evidence,
    /// The paper's claims, checked against the evidence.
    pub claims: Vec<Claim>,
}

impl PaperReport {
    /// Gathers the evidence (reporting each stage through `progress`), then checks the claims against it.
    pub fn build(settings: &ReportSettings, progress: &(dyn Fn(&str) + Sync)) -> Result<Self, ReportError> {
        let evidence = Evidence::gather(settings, progress)?;
        let claims = claims(&evidence);
        Ok(Self { evidence, claims })
    }
}
