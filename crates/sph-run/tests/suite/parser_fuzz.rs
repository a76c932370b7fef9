//! The case parser never panics: random text, random mutations of a valid
//! case file and random `--set` overrides all end in `Ok` or in a
//! `CaseError` whose message names the file.

use proptest::prelude::*;
use sph_run::parse_case;

const VALID: &str = include_str!("../../../../cases/T1.toml");

/// Keys and values worth throwing at the parser.
const KEYS: &[&str] = &[
    "time.end",
    "output.interval",
    "particles.spacing",
    "particles.h_over_spacing",
    "fluid.c0",
    "fluid.rho0",
    "fluid.viscosity",
    "numerics.cfl",
    "numerics.xsph",
    "numerics.shifting",
    "numerics.density_diffusion",
    "scene.step_x",
    "scene.inflow_depth",
    "scene.tailwater_depth",
    "scene.tailgate_station",
    "scene.kind",
    "turbulence.model",
    "nosuch.key",
];
const VALUES: &[&str] = &[
    "0", "-1", "1e308", "nan", "inf", "\"text\"", "true", "[1, 2]", "0.01", "", "{}", "1e-300",
];

fn check(text: &str, overrides: &[String]) -> Result<(), TestCaseError> {
    match parse_case(text, "fuzz.toml", "fuzz", overrides) {
        Ok(_) => Ok(()),
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(msg.contains("fuzz.toml"), "message does not name the file: {msg}");
            prop_assert_eq!(msg.lines().count(), 1, "not one line: {}", msg);
            Ok(())
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_text_never_panics(text in ".{0,400}") {
        check(&text, &[])?;
    }

    #[test]
    fn mutated_case_never_panics(at in 0usize..VALID.len(), cut in 0usize..40, insert in "[ -~\\n]{0,20}") {
        let mut text: String = VALID.chars().take(at).collect();
        text.push_str(&insert);
        text.extend(VALID.chars().skip(at + cut));
        check(&text, &[])?;
    }

    #[test]
    fn random_overrides_never_panic(picks in proptest::collection::vec((0..KEYS.len(), 0..VALUES.len()), 0..4)) {
        let overrides: Vec<String> = picks.iter().map(|&(k, v)| format!("{}={}", KEYS[k], VALUES[v])).collect();
        check(VALID, &overrides)?;
    }
}
