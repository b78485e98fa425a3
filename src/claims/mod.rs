//! The paper's claims, checked: `follower check`, the main job.
//!
//! The claims are data (`paper_checks/claims.toml`, embedded at build time): an id, a
//! short quote, where it stands, the printed statement, the *scene* that computes it
//! ([`scenes`]) and the *rule* that judges the computed value against the printed one
//! ([`rules`], with the one reading of the paper's "~" and "<~"). Adding a claim means
//! adding an entry there and, only if it needs a new computation, one scene.

use crate::problem::{Error, Result};
use serde::{Deserialize, Serialize};
use std::fmt;

mod literature;
pub mod rules;
pub mod scenes;
mod simulation;

pub use rules::{rounds_to_printed, Reading, Rule};
pub use scenes::{Computed, Sample, Value};
pub use simulation::{SHAPES_JSON, VCC_JSON};

/// The claims file, embedded.
pub const CLAIMS_TOML: &str = include_str!("../../paper_checks/claims.toml");

/// The literature's claims on the same filament and its neighbours (SkellySim, Beck's and
/// Leipholz's columns), run after the paper's in a section of their own; embedded.
pub const LITERATURE_TOML: &str = include_str!("../../paper_checks/literature.toml");

const CLAIMS_PATH: &str = "paper_checks/claims.toml";
const LITERATURE_PATH: &str = "paper_checks/literature.toml";

/// One claim as written in `paper_checks/claims.toml`.
#[derive(Debug, Clone)]
pub struct ClaimSpec {
    /// Short name of the claim (`sigma0`), unique in its file.
    pub id: String,
    /// Where the paper states it (`Sec. 3.2`, `Fig. 4`).
    pub location: String,
    /// The paper's words.
    pub quote: String,
    /// The printed value(s) the rule judges against (comma-separated when several).
    pub printed: String,
    /// The scene that computes it (none for a pending claim).
    pub scene: Option<String>,
    /// How the computed value is judged against `printed`.
    pub rule: Rule,
    /// How the paper's wording is read, where the rule alone does not say it.
    pub reading: Option<String>,
    /// The random sample of a property claim.
    pub sample: Option<Sample>,
    /// What a pending claim needs (a scene that does not exist yet).
    pub needs: Option<String>,
    /// The verdict a careful check reaches (tests fail when it changes).
    pub expected: Status,
}

/// A claim as it stands in the TOML, before its rule is read.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawClaim {
    id: String,
    location: String,
    quote: String,
    printed: String,
    scene: Option<String>,
    rule: toml::Value,
    reading: Option<String>,
    sample: Option<Sample>,
    needs: Option<String>,
    expected: Status,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    reading: Reading,
    claim: Vec<RawClaim>,
}

/// A claims file: the reading of "~" and its claims.
#[derive(Debug, Clone)]
pub struct Claims {
    /// The one reading of "~", "<~", ">~" for every claim in the file.
    pub reading: Reading,
    /// The claims, in file order.
    pub claims: Vec<ClaimSpec>,
}

fn claim_error(id: &str, detail: impl fmt::Display) -> Error {
    Error::data(CLAIMS_PATH, format!("claim {id}: {detail}"))
}

/// Reads a claims file; an unknown rule or scene is an [`Error::Data`] naming the claim.
pub fn parse_claims(text: &str) -> Result<Claims> {
    parse_file(text, CLAIMS_PATH)
}

/// Reads the literature's claims file (same schema as the paper's).
pub fn parse_literature(text: &str) -> Result<Claims> {
    parse_file(text, LITERATURE_PATH)
}

fn parse_file(text: &str, path: &str) -> Result<Claims> {
    let claim_error = |id: &str, detail: String| Error::data(path, format!("claim {id}: {detail}"));
    let f: RawFile = toml::from_str(text).map_err(|e| Error::data(path, e))?;
    let mut claims = Vec::with_capacity(f.claim.len());
    for c in f.claim {
        let rule: Rule = c
            .rule
            .try_into()
            .map_err(|e| claim_error(&c.id, format!("rule: {e}")))?;
        match (&rule, &c.scene) {
            (Rule::Pending, _) if c.needs.is_none() => {
                return Err(claim_error(&c.id, "a pending claim says what it needs".into()))
            }
            (Rule::Pending, _) => {}
            (_, None) => return Err(claim_error(&c.id, "no scene".into())),
            (_, Some(name)) if scenes::scene(name).is_none() => {
                return Err(claim_error(&c.id, format!("unknown scene '{name}'")))
            }
            _ => {}
        }
        claims.push(ClaimSpec {
            id: c.id,
            location: c.location,
            quote: c.quote,
            printed: c.printed,
            scene: c.scene,
            rule,
            reading: c.reading,
            sample: c.sample,
            needs: c.needs,
            expected: c.expected,
        });
    }
    Ok(Claims {
        reading: f.reading,
        claims,
    })
}

/// Every claim in the file.
pub fn specs() -> Result<Vec<ClaimSpec>> {
    Ok(parse_claims(CLAIMS_TOML)?.claims)
}

/// Every claim of the literature's file.
pub fn literature_specs() -> Result<Vec<ClaimSpec>> {
    Ok(parse_literature(LITERATURE_TOML)?.claims)
}

/// The outcome of one claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The printed statement holds.
    Reproduced,
    /// The statement as printed is wrong; a corrected form is reproduced.
    Erratum,
    /// The printed statement does not hold (nor, under an erratum rule, its corrected form).
    NotReproduced,
    /// Needs a scene that does not exist yet.
    Pending,
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Status::Reproduced => "reproduced",
            Status::Erratum => "erratum",
            Status::NotReproduced => "not_reproduced",
            Status::Pending => "pending",
        })
    }
}

/// A claim with its verdict.
#[derive(Debug, Clone, Serialize)]
pub struct Verdict {
    /// The claim's id.
    pub id: String,
    /// Where the paper states it.
    pub location: String,
    /// The paper's words.
    pub quote: String,
    /// The printed value(s).
    pub printed: String,
    /// Everything the scene computed, in words.
    pub computed: String,
    /// The primary value(s) of `computed` on one line (at most [`SHORT_WIDTH`] characters).
    pub short: String,
    /// The outcome of the rule.
    pub verdict: Status,
    /// The methods (and resolutions) that produced the computed values.
    pub methods: Vec<String>,
    /// How it was settled: the rule and its reading, the corrected form, what is needed.
    pub note: String,
    #[serde(skip)]
    /// The verdict recorded in the TOML (not written: tests compare it with `verdict`).
    pub expected: Status,
}

/// Verdict counts.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Summary {
    /// Claims reproduced as printed.
    pub reproduced: usize,
    /// Claims wrong as printed, reproduced in a corrected form.
    pub erratum: usize,
    /// Claims not reproduced.
    pub not_reproduced: usize,
    /// Claims waiting for a scene.
    pub pending: usize,
}

/// The whole check.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Every claim's verdict, in file order.
    pub claims: Vec<Verdict>,
    /// The verdict counts.
    pub summary: Summary,
}

/// Widest `short` form.
pub const SHORT_WIDTH: usize = 40;

/// `text` on one line in at most `width` characters, cut only between words (a first
/// word longer than `width` alone is cut).
pub fn clamp_words(text: &str, width: usize) -> String {
    let line = text.split_whitespace().collect::<Vec<_>>().join(" ");
    if line.chars().count() <= width {
        return line;
    }
    let mut out = String::new();
    for word in line.split(' ') {
        let next = if out.is_empty() {
            word.chars().count()
        } else {
            out.chars().count() + 1 + word.chars().count()
        };
        if next + 4 > width {
            break;
        }
        if !out.is_empty() {
            out.push(' ');
        }
        out.push_str(word);
    }
    if out.is_empty() {
        return line.chars().take(width.saturating_sub(3)).collect::<String>() + "...";
    }
    let out = out.trim_end_matches([',', ';', ':']).to_string();
    format!("{out} ...")
}

/// The status the rule gives the computed value, and what was judged, in words.
fn judge(spec: &ClaimSpec, c: &Computed, reading: Reading) -> Result<(Status, String)> {
    let failed: Vec<&str> = c.checks.iter().filter(|(_, ok)| !ok).map(|(w, _)| w.as_str()).collect();
    let holds = |rule: &Rule, value: &Value| {
        rule.holds(value, &spec.printed, reading)
            .map_err(|e| claim_error(&spec.id, e))
    };
    let status = match &spec.rule {
        _ if !failed.is_empty() => Status::NotReproduced,
        Rule::Erratum { printed, corrected } => {
            let (p, k) = match &c.value {
                Value::Forms { printed, corrected } => (printed.as_ref(), corrected.as_ref()),
                v => (v, v),
            };
            if holds(printed, p)? {
                Status::Reproduced
            } else if holds(corrected, k)? {
                Status::Erratum
            } else {
                Status::NotReproduced
            }
        }
        rule => {
            if holds(rule, &c.value)? {
                Status::Reproduced
            } else {
                Status::NotReproduced
            }
        }
    };
    let mut note = format!("rule: {}", spec.rule.describe(&spec.printed, reading));
    if let Some(r) = &spec.reading {
        note.push_str(&format!(" ({r})"));
    }
    if !failed.is_empty() {
        note.push_str(&format!("; NOT FOUND: {}", failed.join(", ")));
    }
    let failing = match (&spec.rule, &c.value) {
        (Rule::Erratum { .. }, _) => Vec::new(),
        (rule, value) => rule.failing(value, &spec.printed, reading),
    };
    if !failing.is_empty() {
        note.push_str(&format!("; does not hold for: {}", failing.join(", ")));
    }
    if !c.note.is_empty() {
        note.push_str(&format!("; {}", c.note));
    }
    Ok((status, note))
}

/// One claim's verdict.
fn run(spec: &ClaimSpec, ctx: &scenes::Context, reading: Reading) -> Result<Verdict> {
    let verdict = |computed: String, short: String, status, methods, note| Verdict {
        id: spec.id.clone(),
        location: spec.location.clone(),
        quote: spec.quote.clone(),
        printed: spec.printed.clone(),
        computed,
        short,
        verdict: status,
        methods,
        note,
        expected: spec.expected,
    };
    let scene = match (&spec.rule, spec.scene.as_deref().and_then(scenes::scene)) {
        (Rule::Pending, _) | (_, None) => {
            let needs = spec.needs.as_deref().unwrap_or("a scene not built yet");
            return Ok(verdict(
                "-".into(),
                "-".into(),
                Status::Pending,
                Vec::new(),
                format!("needs {needs}"),
            ));
        }
        (_, Some(scene)) => scene,
    };
    let input = scenes::Input {
        id: &spec.id,
        printed: &spec.printed,
        sample: spec.sample.as_ref(),
    };
    let c = scene(ctx, &input)?;
    let (status, note) = judge(spec, &c, reading)?;
    let short = clamp_words(c.short.as_deref().unwrap_or(&c.value.short()), SHORT_WIDTH);
    Ok(verdict(c.text, short, status, c.methods, note))
}

/// Runs every claim of the paper, then of the literature (or those in `only`, from either).
pub fn check(only: Option<&[String]>) -> Result<CheckReport> {
    let (paper, literature) = (parse_claims(CLAIMS_TOML)?, parse_literature(LITERATURE_TOML)?);
    unknown_ids(&[&paper, &literature], only)?;
    let ctx = scenes::Context::default();
    let Report { claims, summary } = run_claims(&paper, only, &ctx)?;
    Ok(CheckReport {
        claims,
        summary,
        literature: run_claims(&literature, only, &ctx)?,
    })
}

/// An id of `only` that no file has is an error naming it (`--only`), and so is an
/// empty `only` (Python's `check(only=[])` checked nothing and reported no failure).
fn unknown_ids(files: &[&Claims], only: Option<&[String]>) -> Result<()> {
    if only.is_some_and(|ids| ids.is_empty()) {
        return Err(Error::InvalidText {
            name: "only",
            value: String::new(),
            reason: "no claim id given (omit it to check every claim)".into(),
        });
    }
    let ids = || files.iter().flat_map(|f| &f.claims).map(|s| s.id.as_str());
    for id in only.unwrap_or_default() {
        if !ids().any(|known| known == id) {
            // The ids themselves: the claims files are not beside an installed module.
            return Err(Error::InvalidText {
                name: "only",
                value: id.clone(),
                reason: format!("unknown claim id; the ids are {}", ids().collect::<Vec<_>>().join(", ")),
            });
        }
    }
    Ok(())
}

/// Runs the claims of a parsed file (or those in `only`).
pub fn check_claims(file: &Claims, only: Option<&[String]>) -> Result<Report> {
    unknown_ids(&[file], only)?;
    run_claims(file, only, &scenes::Context::default())
}

fn run_claims(file: &Claims, only: Option<&[String]>, ctx: &scenes::Context) -> Result<Report> {
    let specs = &file.claims;
    let mut claims = Vec::new();
    let mut summary = Summary::default();
    for spec in specs.iter().filter(|s| only.is_none_or(|ids| ids.contains(&s.id))) {
        let v = run(spec, ctx, file.reading)?;
        match v.verdict {
            Status::Reproduced => summary.reproduced += 1,
            Status::Erratum => summary.erratum += 1,
            Status::NotReproduced => summary.not_reproduced += 1,
            Status::Pending => summary.pending += 1,
        }
        claims.push(v);
    }
    Ok(Report { claims, summary })
}

/// The verdict on one claim (the paper's or the literature's), by id.
pub fn verdict(id: &str) -> Result<Verdict> {
    let r = check(Some(&[id.to_string()]))?;
    Ok(r.claims
        .into_iter()
        .chain(r.literature.claims)
        .next()
        .expect("the id is known"))
}

/// The whole check: the paper's claims and their summary, then the literature's in a
/// section of their own (JSON: `claims`, `summary`, `literature: {claims, summary}`).
#[derive(Debug, Clone, Serialize)]
pub struct CheckReport {
    /// The paper's claims (`paper_checks/claims.toml`).
    pub claims: Vec<Verdict>,
    /// Their verdict counts.
    pub summary: Summary,
    /// The literature's claims and counts (`paper_checks/literature.toml`).
    pub literature: Report,
}

impl CheckReport {
    /// The paper's section as a [`Report`] of its own.
    pub fn paper(&self) -> Report {
        Report {
            claims: self.claims.clone(),
            summary: self.summary,
        }
    }

    /// The ids of the paper's claims not reproduced, in file order.
    pub fn not_reproduced_ids(&self) -> Vec<&str> {
        self.claims
            .iter()
            .filter(|c| c.verdict == Status::NotReproduced)
            .map(|c| c.id.as_str())
            .collect()
    }

    /// The ids of every claim not reproduced, the paper's first.
    pub fn all_not_reproduced_ids(&self) -> Vec<&str> {
        let mut ids = self.not_reproduced_ids();
        ids.extend(self.literature.not_reproduced_ids());
        ids
    }

    /// paper_checks/REPORT.md: the paper's section, then the literature's.
    pub fn to_markdown(&self) -> String {
        let s = self.literature.summary;
        let mut md = self.paper().to_markdown();
        md.push_str(&format!(
            "\n# Literature checks\n\nFrom `paper_checks/literature.toml`: printed numbers of other sources on this filament and its \
             neighbours (a distributed follower load, the undamped columns of Beck and Leipholz), judged by the same rules and \
             reading of \"~\".\n\n**{} reproduced, {} errata, {} not reproduced, {} pending.**\n\n",
            s.reproduced, s.erratum, s.not_reproduced, s.pending
        ));
        md.push_str(&self.literature.markdown_body());
        md
    }
}

impl Report {
    /// The ids of the claims not reproduced, in file order.
    pub fn not_reproduced_ids(&self) -> Vec<&str> {
        self.claims
            .iter()
            .filter(|c| c.verdict == Status::NotReproduced)
            .map(|c| c.id.as_str())
            .collect()
    }

    /// paper_checks/REPORT.md.
    pub fn to_markdown(&self) -> String {
        let s = self.summary;
        let mut md = format!(
            "# Paper checks\n\nGenerated by `follower check --report paper_checks/REPORT.md` from `paper_checks/claims.toml`. \
             Each claim is judged by the rule beside its printed value there, \
             with one reading of the paper's \"~\" and \"<~\" (its `[reading]` table); the note of each claim states its rule.\n\n\
             **{} reproduced, {} errata, {} not reproduced, {} pending.**\n\n",
            s.reproduced, s.erratum, s.not_reproduced, s.pending
        );
        md.push_str(&self.markdown_body());
        md
    }

    /// The table of verdicts and one section per claim.
    fn markdown_body(&self) -> String {
        let mut md = String::from("| id | where | printed | verdict |\n|---|---|---|---|\n");
        for c in &self.claims {
            md.push_str(&format!(
                "| [{}](#{}) | {} | {} | **{}** |\n",
                c.id, c.id, c.location, c.printed, c.verdict
            ));
        }
        for c in &self.claims {
            md.push_str(&format!(
                "\n## {}\n\n> {}\n\n- where: {}\n- printed: {}\n- computed: {}\n- methods: {}\n- verdict: **{}**\n- {}\n",
                c.id,
                c.quote,
                c.location,
                c.printed,
                c.computed,
                if c.methods.is_empty() { "-".to_string() } else { c.methods.join("; ") },
                c.verdict,
                c.note
            ));
        }
        md
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_claims_file_parses_and_ids_are_unique() {
        let s = specs().unwrap();
        let mut ids: Vec<&str> = s.iter().map(|c| c.id.as_str()).collect();
        ids.sort();
        let n = ids.len();
        ids.dedup();
        assert_eq!(ids.len(), n);
    }

    const ONE: &str = "[reading]\nslack_in_last_digit = 0.5\n[[claim]]\nid = \"x1\"\nlocation = \"-\"\nquote = \"-\"\n\
                       printed = \"37.7\"\nexpected = \"reproduced\"\n";

    fn data_error_naming_x1(text: &str) {
        match parse_claims(text) {
            Err(Error::Data { detail, .. }) => assert!(detail.contains("claim x1"), "{detail}"),
            other => panic!("expected a data error, got {other:?}"),
        }
    }

    #[test]
    fn unknown_rules_and_scenes_are_data_errors_naming_the_claim() {
        data_error_naming_x1(&format!("{ONE}scene = \"sigma0\"\nrule = \"roughly\"\n"));
        data_error_naming_x1(&format!("{ONE}scene = \"no_such_scene\"\nrule = \"rounds\"\n"));
        data_error_naming_x1(&format!(
            "{ONE}scene = \"sigma0\"\nrule = {{ monotone = \"sideways\" }}\n"
        ));
        assert!(parse_claims(&format!("{ONE}scene = \"sigma0\"\nrule = \"rounds\"\n")).is_ok());
    }

    /// A rule that does not fit its scene's value is a data error naming the claim.
    #[test]
    fn a_rule_that_does_not_fit_its_scene_is_a_data_error() {
        let file = parse_claims(&format!("{ONE}scene = \"drag_ratio\"\nrule = \"property\"\n")).unwrap();
        match check_claims(&file, None) {
            Err(Error::Data { detail, .. }) => assert!(detail.contains("claim x1"), "{detail}"),
            other => panic!("expected a data error, got {other:?}"),
        }
    }

    #[test]
    fn short_forms_are_cut_between_words() {
        assert_eq!(clamp_words("a b", 40), "a b");
        let s = clamp_words("alpha beta gamma delta epsilon zeta eta theta iota", 20);
        assert!(s.chars().count() <= 20, "{s}");
        assert_eq!(s, "alpha beta gamma ...");
    }
}
