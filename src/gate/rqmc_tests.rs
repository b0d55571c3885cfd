use super::*;
use crate::estimators::Estimate;
use crate::stats::Accumulator;

/// The quantiles the docs quote (two-sided, `R − 1` degrees of freedom; the normal's are
/// 3.89 at 10⁻⁴ and 4.42 at 10⁻⁵).
#[test]
fn the_quoted_t_quantiles() {
    let q = |alpha: f64, dof: f64| student_t_isf(0.5 * alpha, dof).unwrap();
    let got = [
        q(1e-4, 15.0),
        q(1e-5, 15.0),
        q(1e-4, 7.0),
        q(1e-5, 7.0),
        q(1e-5, 3.0),
    ];
    println!("t quantiles: {got:?}");
    for (g, want) in got.iter().zip([5.24, 6.50, 7.88, 11.21, 60.4]) {
        assert!((g / want - 1.0).abs() < 0.02, "{g} against {want}");
    }
}

/// `R` replicas of one value with means `means` (each of 1000 samples around its mean).
fn estimate(means: &[f64]) -> (Estimate, Vec<Vec<Accumulator>>) {
    let replicas: Vec<Vec<Accumulator>> = means
        .iter()
        .map(|&m| vec![Accumulator::from_slice(&[m - 0.1, m + 0.1])])
        .collect();
    let mut pooled = replicas[0][0];
    for r in &replicas[1..] {
        pooled.merge(&r[0]);
    }
    let est = Estimate {
        estimator: "e".into(),
        sensor: "s".into(),
        terms: 1,
        values: vec![pooled],
        tails: Vec::new(),
        samples: pooled.count(),
        seconds: 0.0,
        diagnostics: Vec::new(),
        misplaced: 0,
    };
    (est, replicas)
}

/// Replica means spread by 1e-6 around 1: a pass at 1 with the power to see 1e-4, a
/// failure at 1.0001 (the sibling), and the per-sample spread (±0.1) does not enter.
#[test]
fn judged_on_the_replica_means() {
    let means: Vec<f64> = (0..16).map(|i| 1.0 + 1e-6 * (i as f64 - 7.5)).collect();
    let sens = Sensitivity {
        relative_bias: 1e-4,
        power: 0.9,
    };
    let (est, reps) = estimate(&means);
    let pass = judge_replicas(est.clone(), &reps, &[1.0], 1e-5, &sens).unwrap();
    assert_eq!(pass.verdict, Verdict::Pass, "{pass}");
    assert_eq!(pass.tests[0].dof, 15.0);
    let fail = judge_replicas(est, &reps, &[1.0001], 1e-5, &sens).unwrap();
    assert_eq!(fail.verdict, Verdict::Fail, "{fail}");
    // Too little power: a bias of 1e-7 is below the resolution.
    let (est, reps) = estimate(&means);
    let weak = Sensitivity {
        relative_bias: 1e-7,
        power: 0.9,
    };
    let low = judge_replicas(est, &reps, &[1.0], 1e-5, &weak).unwrap();
    assert_eq!(low.verdict, Verdict::Inconclusive, "{low}");
}
