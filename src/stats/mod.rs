//! Statistics at the ground layer: streaming accumulators, hypothesis tests, goodness of
//! fit, multiple-testing control and convergence. Knows nothing of light transport.
//!
//! Accuracy of the distribution functions, measured against scipy/mpmath by
//! `tests/stats_reference.rs` (relative error):
//! * normal sf/cdf: ≤ 2e-16·(1 + z²); normal quantile ≤ 3e-16 (down to p = 1e-300);
//! * Student t sf: ≤ 4e-11 for every ν > 0 tested (0.7 … 1e12), switch at
//!   [`T_SWITCH_DOF`] = 1e4 from statrs' incomplete beta to a 9-term 1/ν expansion;
//!   t quantile ≤ 4e-12 (Newton on the sf; statrs' t inverse is never called);
//! * chi-square sf: ≤ 2e-12 for ν ≤ 1e4, ≤ 1.2e-10 up to 1e5 ([`CHI2_DOF_RANGE`]);
//! * Kolmogorov sf: ≤ 1e-9 where exact (n ≤ 140, tails, or MTW matrix ≤ 199²), ~2e-3
//!   with the Stephens-corrected limit for large n at moderate p.

pub mod accumulator;
pub mod binomial;
pub mod chi2;
pub mod convergence;
pub mod dist;
pub mod error;
pub mod gpd;
pub mod johnson;
pub mod ks;
#[cfg(test)]
mod moments_tests;
pub mod multiple;
pub mod normality;
#[cfg(test)]
mod normality_tests;
pub mod one_sample;
pub mod power;
pub mod replicas;
#[cfg(test)]
mod replicas_tests;
pub mod student_t;
pub mod tail;
#[cfg(test)]
mod tail_tests;
pub mod welch;

pub use accumulator::Accumulator;
pub use binomial::clopper_pearson;
pub use chi2::{chi2_test, Chi2Cell, Chi2Config, Chi2Domain, Chi2Error, Chi2Report};
pub use convergence::{efficiency, loglog_slope, time_to_target, Projection, SlopeFit};
pub use dist::{
    chi2_sf, normal_cdf, normal_isf, normal_pdf, normal_quantile, normal_sf, student_t_cdf,
    student_t_isf, student_t_pdf, student_t_quantile, student_t_sf, two_sided_normal_p_value,
    two_sided_t_p_value, DistError, CHI2_DOF_RANGE, T_SWITCH_DOF,
};
pub use error::StatsError;
pub use johnson::{johnson_t_test, JohnsonT};
pub use ks::{kolmogorov_sf, ks_uniform, smirnov_sf, KsResult};
pub use multiple::{
    correct, family_p_value, family_wise_rate, holm_bonferroni, sidak_adjusted_p, sidak_alpha,
    Corrected, Correction, HolmResult,
};
pub use normality::{pooled_skewness, CannotJudge, Judgeable, NormalityRule, Thresholds};
pub use one_sample::{
    confidence_interval, equal_to_rounding, one_sample_t_test, OneSampleResult, ROUNDING_TOLERANCE,
};
pub use power::{
    achieved_power, detectable_shift, power, resolution, samples_for_power, samples_to_detect,
};
pub use replicas::{replica_variances_agree, ReplicaVariances};
pub use tail::{NoTailFit, TailDiagnosis, TailFit, TailSketch, DEEP_TAIL_LEN, HEAVY_TAIL_K};
pub use welch::{welch_satterthwaite_dof, welch_t_test, WelchResult};
