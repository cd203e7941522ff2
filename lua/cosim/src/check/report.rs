//! The three report formats of `cosim check`: text lines with a count, JSON, and
//! JUnit XML for CI systems.

use super::{Finding, Outcome};
use std::path::Path;

pub fn text(findings: &[Finding]) -> String {
    let mut out = String::new();
    for f in findings {
        out.push_str(&format!(
            "{} {}{}: {} [{}]{}\n",
            f.outcome.name(),
            f.id,
            if f.policy { " (policy)" } else { "" },
            f.detail,
            f.section,
            f.seconds.map(|s| format!(" ({s:.2} s)")).unwrap_or_default()
        ));
    }
    let count = |o| findings.iter().filter(|f| f.outcome == o).count();
    out.push_str(&format!(
        "{} passed, {} failed, {} skipped\n",
        count(Outcome::Pass),
        count(Outcome::Fail),
        count(Outcome::Skip)
    ));
    out
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

pub fn json(fmu: &Path, findings: &[Finding]) -> String {
    let items: Vec<String> = findings
        .iter()
        .map(|f| {
            format!(
                "{{\"id\":{},\"outcome\":{},\"policy\":{},\"section\":{},\"detail\":{},\"seconds\":{}}}",
                json_string(&f.id),
                json_string(f.outcome.name()),
                f.policy,
                json_string(&f.section),
                json_string(&f.detail),
                f.seconds.map_or("null".to_string(), |s| format!("{s}"))
            )
        })
        .collect();
    format!("{{\"fmu\":{},\"findings\":[{}]}}\n", json_string(&fmu.display().to_string()), items.join(","))
}

/// One JUnit document for every FMU checked: a `<testsuites>` of their suites.
pub fn junit(suites: &[String]) -> String {
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n{}</testsuites>\n", suites.concat())
}

/// The JUnit `<testsuite>` of one FMU.
pub fn junit_suite(fmu: &Path, findings: &[Finding]) -> String {
    let esc = |s: &str| s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;");
    let failures = findings.iter().filter(|f| f.outcome == Outcome::Fail).count();
    let skipped = findings.iter().filter(|f| f.outcome == Outcome::Skip).count();
    let mut out = format!(
        "<testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" skipped=\"{skipped}\">\n",
        esc(&fmu.display().to_string()),
        findings.len()
    );
    for f in findings {
        out.push_str(&format!("  <testcase classname=\"cosim.check\" name=\"{}\">", esc(&f.id)));
        match f.outcome {
            Outcome::Fail => {
                out.push_str(&format!("<failure message=\"{}\">{}</failure>", esc(&f.detail), esc(&f.section)))
            }
            Outcome::Skip => out.push_str(&format!("<skipped message=\"{}\"/>", esc(&f.detail))),
            Outcome::Pass => {}
        }
        out.push_str("</testcase>\n");
    }
    out.push_str("</testsuite>\n");
    out
}
