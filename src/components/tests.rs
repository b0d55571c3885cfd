//! The verdict logic of the component checks, on hand-made chi-square reports: a case
//! rejected by Holm fails, a case with samples where the pdf is zero fails whatever its
//! p-value, an untestable case is inconclusive; residuals and file names.

use super::report::{adjudicate, chi_square_check, holm_adjusted, RawCase};
use super::*;
use crate::stats::{Chi2Cell, Chi2Report};

fn report(p_value: f64, outside_domain: usize) -> Chi2Report {
    Chi2Report {
        statistic: 10.0,
        dof: 9,
        p_value,
        alpha: 1e-4,
        passed: p_value >= 1e-4 && outside_domain == 0,
        worst_cells: vec![Chi2Cell {
            ix: 1,
            iy: 2,
            x: [0.0, 0.1],
            y: [0.0, 0.2],
            observed: 30.0,
            expected: 10.0,
        }],
        zero_expected_hit: None,
        outside_domain,
        samples: 100,
        pdf_integral: 1.0,
        resolution: [3, 3],
    }
}

fn judge(raw: Vec<RawCase>) -> Check {
    let p: Vec<f64> = raw
        .iter()
        .filter_map(|r| match r {
            RawCase::Tested(r) => Some(r.p_value),
            RawCase::Untestable { .. } => None,
        })
        .collect();
    let adjusted = holm_adjusted(&p, 1e-4);
    let labelled = raw
        .into_iter()
        .enumerate()
        .map(|(i, r)| (format!("case {i}"), r, 0))
        .collect();
    let cases = adjudicate(labelled, &adjusted, 1e-4);
    chi_square_check(&cases, 1e-4, p.len())
}

#[test]
fn holm_rejection_fails_and_names_the_worst_case_and_cell() {
    // 4e-5 × 3 = 1.2e-4 > 1e-4 after Holm: passes; 1e-6 × 3 = 3e-6: fails.
    let pass = judge(vec![
        RawCase::Tested(report(4e-5, 0)),
        RawCase::Tested(report(0.5, 0)),
        RawCase::Tested(report(0.9, 0)),
    ]);
    assert_eq!(pass.verdict, Verdict::Pass, "{pass}");
    let fail = judge(vec![
        RawCase::Tested(report(0.5, 0)),
        RawCase::Tested(report(1e-6, 0)),
        RawCase::Tested(report(0.9, 0)),
    ]);
    assert_eq!(fail.verdict, Verdict::Fail, "{fail}");
    assert!(
        fail.detail.contains("worst: case 1") && fail.detail.contains("(O − E)/√E = +6.3"),
        "{fail}"
    );
}

#[test]
fn samples_outside_the_domain_fail_whatever_the_p_value() {
    let c = judge(vec![RawCase::Tested(report(0.9, 2))]);
    assert_eq!(c.verdict, Verdict::Fail, "{c}");
    assert!(c.detail.contains("2 samples outside the domain"), "{c}");
}

#[test]
fn untestable_cases_are_inconclusive_unless_they_are_defects() {
    let c = judge(vec![
        RawCase::Tested(report(0.5, 0)),
        RawCase::Untestable {
            reason: "too few bins".into(),
            fail: false,
        },
    ]);
    assert_eq!(c.verdict, Verdict::Inconclusive, "{c}");
    assert!(c.detail.contains("too few bins"), "{c}");
    let c = judge(vec![RawCase::Untestable {
        reason: "no value drawn".into(),
        fail: true,
    }]);
    assert_eq!(c.verdict, Verdict::Fail, "{c}");
}

#[test]
fn residuals_and_file_names() {
    let h = Histogram {
        rect: crate::stats::Chi2Domain {
            x: [0.0, 1.0],
            y: [0.0, 1.0],
        },
        resolution: [3, 1],
        axis_names: ["a", "b"],
        observed: vec![14.0, 0.0, 2.0],
        expected: vec![9.0, 0.0, 0.0],
        declined: [0.0, 0.0],
    };
    assert!((h.residual(0) - 5.0 / 3.0).abs() < 1e-15);
    assert_eq!(h.residual(1), 0.0);
    assert_eq!(h.residual(2), f64::INFINITY);
    assert_eq!(h.worst(), (2, 0, f64::INFINITY));
    assert_eq!(picture::slug("My BSDF, ρ = 0.5!"), "my-bsdf-0-5");
    assert_eq!(picture::slug("∫∫"), "component");
}

#[test]
fn stream_seeds_differ_and_are_stable() {
    assert_ne!(stream_seed(1, 0), stream_seed(1, 1));
    assert_ne!(stream_seed(1, 0), stream_seed(2, 0));
    assert_eq!(stream_seed(7, 3), stream_seed(7, 3));
}
