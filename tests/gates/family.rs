//! The family of tests of correct things in this binary, against the bound the per-gate
//! α is split over ([`super::budget`]).

use super::budget::{alpha, FAMILY_ALPHA, GATE_BOUND};
use super::cases::all_cases;
use super::identity::identity_cases;
use super::matrix::count_gates;
use super::walks::walk_gates;

#[test]
fn the_family_fits_its_bound() {
    let matrix = count_gates(&all_cases());
    let walks = walk_gates().len();
    let identity = identity_cases().len();
    let calibration = super::calibration::GATES + super::rqmc::GATES;
    let external = super::external::external_cases().len() + super::closed_form::GATES;
    let dielectric = super::dielectric::dielectric_gate_count();
    let total = matrix + walks + identity + calibration + external + dielectric;
    println!(
        "FAMILY | {total} tests of correct estimators (matrix {matrix}, walks {walks}, identity {identity}, calibration {calibration}, external {external}, dielectric {dielectric}) ≤ {GATE_BOUND}: α = {:.3e} each, family-wise ≤ {FAMILY_ALPHA}",
        alpha()
    );
    assert!(
        total <= GATE_BOUND,
        "{total} tests > the bound {GATE_BOUND}"
    );
}
