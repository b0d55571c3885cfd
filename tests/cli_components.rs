//! `furnace check-sampler` and `furnace check-bsdf` on the shipped components and their
//! planted siblings: the verdict text, the exit status and the pictures (each check at
//! its stated α = 1e-4 on a fixed seed, so the verdicts are reproducible).

mod common;

use common::*;

#[test]
fn check_sampler_passes_a_shipped_sampler_and_fails_its_planted_sibling() {
    let dir = scratch("check-sampler");
    let o = furnace(
        &dir,
        &["check-sampler", "cosine-hemisphere", "--pictures", "pics"],
    );
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with("cosine-hemisphere: PASS"), "{out}");
    assert!(
        out.contains("chi-square: PASS") && out.contains("normalisation: PASS"),
        "{out}"
    );
    assert!(
        !dir.join("pics/cosine-hemisphere.svg").exists(),
        "a passing sampler drew a picture"
    );
    let json = read_json(&dir.join("pics/cosine-hemisphere.json"));
    assert_eq!(json["component"], "cosine-hemisphere");
    assert_eq!(json["checks"][0]["kind"], "chi_square");
    assert_eq!(json["checks"][0]["verdict"], "pass");

    let o = furnace(
        &dir,
        &["check-sampler", "planted-pdf-factor", "--pictures", "pics"],
    );
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with("planted-pdf-factor: FAIL"), "{out}");
    assert!(
        out.contains("chi-square: FAIL") && out.contains("residual (O − E)/√E"),
        "{out}"
    );
    assert!(out.contains("normalisation: FAIL: ∫ pdf = 0.75"), "{out}");
    let json = read_json(&dir.join("pics/planted-pdf-factor.json"));
    assert_eq!(json["checks"][1]["verdict"], "fail");
    assert!((json["checks"][1]["figure"].as_f64().unwrap() - 0.75).abs() < 1e-9);
    let svg = std::fs::read_to_string(dir.join("pics/planted-pdf-factor.svg")).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("(O − E)/√E"),
        "{svg:.200}"
    );
}

/// The solid-angle samplers of rectangles, triangles and parallelograms pass all three
/// checks; their planted siblings (the small-rectangle solid angle, the area density kept)
/// fail, with a picture.
#[test]
fn check_sampler_passes_the_spherical_polygons_and_fails_their_planted_siblings() {
    let dir = scratch("check-sampler-spherical");
    for name in [
        "spherical-rectangle",
        "spherical-triangle",
        "spherical-parallelogram",
    ] {
        let o = furnace(&dir, &["check-sampler", name, "--pictures", "pics"]);
        let out = stdout(&o);
        assert_eq!(o.status.code(), Some(0), "{out}{}", stderr(&o));
        assert!(out.starts_with(&format!("{name}: PASS")), "{out}");
        for check in [
            "chi-square: PASS",
            "normalisation: PASS",
            "pdf consistency: PASS",
        ] {
            assert!(out.contains(check), "{out}");
        }
    }
    for name in [
        "planted-spherical-rectangle-planar-solid-angle",
        "planted-spherical-triangle-area-pdf",
    ] {
        let o = furnace(&dir, &["check-sampler", name, "--pictures", "pics"]);
        let out = stdout(&o);
        assert_eq!(o.status.code(), Some(1), "{out}{}", stderr(&o));
        assert!(out.starts_with(&format!("{name}: FAIL")), "{out}");
        assert!(out.contains("chi-square: FAIL"), "{out}");
        assert!(dir.join(format!("pics/{name}.svg")).exists(), "{out}");
    }
}

#[test]
fn check_bsdf_passes_shading_normals_and_fails_the_adjoint_without_their_factor() {
    let dir = scratch("check-bsdf");
    let o = furnace(&dir, &["check-bsdf", "shading-normal"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("adjointness: PASS"), "{out}");
    assert!(out.contains("energy: NOT APPLICABLE"), "{out}");

    let o = furnace(
        &dir,
        &[
            "check-bsdf",
            "planted-adjoint-without-shading-factor",
            "--seed",
            "3",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("adjointness: FAIL") && out.contains("chi-square: PASS"),
        "{out}"
    );
    let picture = dir.join("reports/components/planted-adjoint-without-shading-factor.svg");
    assert!(picture.exists(), "{out}");
    assert!(out.contains("picture: reports/components/"), "{out}");
}

#[test]
fn check_bsdf_draws_pictures_on_request_and_fails_a_half_domain_sampler() {
    let dir = scratch("check-bsdf-pictures");
    let o = furnace(&dir, &["check-bsdf", "lambertian", "--always-pictures"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(dir.join("reports/components/lambertian.svg").exists());
    let o = furnace(&dir, &["check-bsdf", "planted-half-domain"]);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("chi-square: FAIL"), "{}", stdout(&o));
}

#[test]
fn component_commands_list_their_components_and_refuse_unknown_ones() {
    let dir = scratch("check-components-names");
    let o = furnace(&dir, &["check-bsdf"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).contains("planted-adjoint-without-shading-factor"));
    let o = furnace(&dir, &["check-sampler", "no-such-sampler"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("unknown sampler \"no-such-sampler\"") && err.contains("uniform-disk"),
        "{err}"
    );
}
