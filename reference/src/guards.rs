//! The guards the step shaders add to the lab's formulas, as text: where each is, why,
//! and the lab's text it replaces, so that a test can rebuild a step's shader with the
//! lab's formulas as written and show what the guards change (nothing, where the lab's
//! formulas are defined).

use std::ops::RangeInclusive;

use anyhow::{bail, Result};

/// One guard in the step shaders.
#[derive(Clone, Debug)]
pub struct Guard {
    pub name: &'static str,
    /// The undefined case it handles, and the value it chooses there.
    pub why: &'static str,
    /// The steps whose shaders have it (the lab section that brings its formula on).
    pub steps: RangeInclusive<usize>,
    pub guarded: &'static str,
    pub lab: &'static str,
}

pub const GUARDS: [Guard; 5] = [
    Guard {
        name: "direction to the light",
        why: "light exactly at the shaded point: no direction, so no direct light",
        steps: 2..=9,
        guarded: "safeNormalize(viewSpaceLightPosition - v2f_viewSpacePosition)",
        lab: "normalize(viewSpaceLightPosition - v2f_viewSpacePosition)",
    },
    Guard {
        name: "normal",
        why: "zero normal: no orientation, so no direct light; the mirror term sees it edge-on",
        steps: 2..=9,
        guarded: "safeNormalize(v2f_viewSpaceNormal)",
        lab: "normalize(v2f_viewSpaceNormal)",
    },
    Guard {
        name: "half vector",
        why: "light exactly opposite the eye direction: no half vector, so no highlight",
        steps: 5..=9,
        guarded: "safeNormalize(viewSpaceDirToEye + viewSpaceDirToLight)",
        lab: "normalize(viewSpaceDirToEye + viewSpaceDirToLight)",
    },
    Guard {
        name: "Blinn-Phong pow",
        why: "pow(0, y <= 0): a facet facing away reflects nothing at any exponent",
        steps: 5..=9,
        guarded: "cosHalfNormal > 0.0 ? pow(cosHalfNormal, material_specular_exponent) : 0.0",
        lab: "pow(cosHalfNormal, material_specular_exponent)",
    },
    Guard {
        name: "Schlick pow",
        why: "1 - cos below 0 after rounding (cos of unit vectors above 1): pow of a negative",
        steps: 7..=9,
        guarded: "pow(max(0.0, 1.0 - cosAngle), 5.0)",
        lab: "pow(1.0 - cosAngle, 5.0)",
    },
];

/// Step `step`'s shader source with the lab's formulas instead of the guards. Fails if
/// a guard the step should have is missing (the shader changed: update [`GUARDS`]).
pub fn lab_formulas(step: usize, source: &str) -> Result<String> {
    let mut text = source.to_string();
    for guard in GUARDS.iter().filter(|g| g.steps.contains(&step)) {
        if !text.contains(guard.guarded) {
            bail!(
                "step {step}'s shader lacks the {} guard `{}`",
                guard.name,
                guard.guarded
            );
        }
        text = text.replace(guard.guarded, guard.lab);
    }
    for guard in GUARDS.iter().filter(|g| !g.steps.contains(&step)) {
        if text.contains(guard.guarded) {
            bail!(
                "step {step}'s shader has the {} guard, which its section does not need",
                guard.name
            );
        }
    }
    Ok(text)
}
