//! What differs, in words, for a failing file that no known mistake explains: in the
//! step's own terms (no light at step 1; the texture lookup named when only the
//! texture shows the difference).

use super::{Difference, Verdict, P99_CODES};
use crate::exercise::references::References;
use crate::exercise::views::LIGHT_BEHIND_CAMERA;

/// The share of the differing pixels, in %, that must lie where a map shows for the
/// difference to be put down to the map's lookup.
const ONLY_WHERE_MAPS_SHOW: usize = 95;

/// Phrases for a failing file that no known mistake explains.
pub(super) fn what_differs(
    references: &References,
    frames: &[image::RgbImage],
    verdict: &Verdict,
) -> Vec<String> {
    let mut phrases = Vec::new();
    let failing: Vec<usize> = (0..verdict.views.len())
        .filter(|&i| !verdict.views[i].passes())
        .collect();
    let names: Vec<&str> = failing
        .iter()
        .map(|&i| verdict.views[i].name.as_str())
        .collect();
    phrases.push(format!("views that differ: {}", names.join(", ")));
    phrases.extend(term_phrases(references, verdict));
    phrases.extend(light_phrase(references, frames));
    let non_finite = verdict.non_finite();
    if non_finite > 0 {
        phrases.push(format!(
            "{non_finite} pixels are NaN or infinite (a division by zero, or pow or sqrt of a negative number?)"
        ));
    }
    let tally = Tally::of(references, frames, &failing);
    if tally.differing > 0 {
        phrases.extend(tally.phrases(references));
    }
    // Had it been the previous step's picture, that would have been named.
    if references.candidates.iter().any(|(c, _)| c.previous_step) {
        phrases.push(
            "it is not the previous step's picture either: this section's change is made, but differs"
                .into(),
        );
    }
    phrases
}

/// Per term, whether every view that shows it alone matches.
fn term_phrases(references: &References, verdict: &Verdict) -> Vec<String> {
    let mut terms: Vec<(&str, bool, Vec<&str>)> = Vec::new();
    for (i, view) in references.views.iter().enumerate() {
        let Some(term) = view.isolates else { continue };
        let passes = verdict.views[i].passes();
        match terms.iter_mut().find(|(t, ..)| *t == term) {
            Some((_, all, names)) => {
                *all &= passes;
                names.push(&view.name);
            }
            None => terms.push((term, passes, vec![&view.name])),
        }
    }
    terms
        .into_iter()
        .map(|(term, passes, names)| {
            let result = if passes { "matches" } else { "differs" };
            format!("{term} alone {result} (views: {})", names.join(", "))
        })
        .collect()
}

/// Said when moving the light changes the answer's picture but not the student's.
fn light_phrase(references: &References, frames: &[image::RgbImage]) -> Option<String> {
    let index = |name: &str| references.views.iter().position(|v| v.name == name);
    let (d, l) = (index("default")?, index(LIGHT_BEHIND_CAMERA)?);
    let student = Difference::of(&frames[d], &frames[l]);
    let answer = Difference::of(&references.expected[d], &references.expected[l]);
    (student.passes() && !answer.passes())
        .then(|| "it does not depend on the light (moving the light changes nothing)".into())
}

/// Over the pixels that differ: brighter or darker, black, or the background, and how
/// many lie where each map shows.
#[derive(Default)]
struct Tally {
    differing: usize,
    black: usize,
    background: usize,
    /// The sum of the student's luma less the answer's.
    signed: f64,
    /// Per map of `References::maps`, the differing pixels where it shows.
    on_map: Vec<usize>,
    on_any_map: usize,
}

impl Tally {
    fn of(references: &References, frames: &[image::RgbImage], failing: &[usize]) -> Tally {
        let mut tally = Tally {
            on_map: vec![0; references.maps.len()],
            ..Tally::default()
        };
        for &i in failing {
            let (frame, expected) = (&frames[i], &references.expected[i]);
            let clear = *expected.get_pixel(0, 0);
            for (index, (p, q)) in frame.pixels().zip(expected.pixels()).enumerate() {
                let most = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
                if most <= P99_CODES {
                    continue;
                }
                tally.differing += 1;
                tally.black += (p.0 == [0, 0, 0]) as usize;
                tally.background += (*p == clear) as usize;
                let luma = |c: &image::Rgb<u8>| {
                    0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64
                };
                tally.signed += luma(p) - luma(q);
                let mut shown = false;
                for (count, (_, white)) in tally.on_map.iter_mut().zip(&references.maps) {
                    let Some(white) = white.get(i) else { continue };
                    let (x, y) = (index as u32 % white.width(), index as u32 / white.width());
                    if white.get_pixel(x, y) != q {
                        *count += 1;
                        shown = true;
                    }
                }
                tally.on_any_map += shown as usize;
            }
        }
        tally
    }

    /// What the tally says, in words; `differing` is not 0.
    fn phrases(&self, references: &References) -> Vec<String> {
        let mut phrases = Vec::new();
        let share = |n: usize| n * 100 / self.differing;
        let mean = self.signed / self.differing as f64;
        // Only where a map shows: the lookup, not the light or the maths after it.
        let lookup = share(self.on_any_map) >= ONLY_WHERE_MAPS_SHOW;
        if lookup {
            let mut named: Vec<&str> = (references.maps.iter().zip(&self.on_map))
                .filter(|(_, &n)| share(n) >= 50)
                .map(|((name, _), _)| *name)
                .collect();
            if named.is_empty() {
                named = references.maps.iter().map(|(name, _)| *name).collect();
            }
            phrases.push(format!(
                "only where a texture shows ({} % of the pixels that differ): {} differs",
                share(self.on_any_map),
                named.join(", or ")
            ));
        }
        if share(self.black) >= 50 {
            phrases.push(format!(
                "black where the answer is not ({} % of the pixels that differ)",
                share(self.black)
            ));
        } else if share(self.background) >= 50 {
            phrases.push(format!(
                "the background shows where the model should be ({} % of the pixels that differ): fragments discarded, or alpha 0?",
                share(self.background)
            ));
        } else if mean.abs() >= 2.0 {
            let word = if mean < 0.0 { "darker" } else { "brighter" };
            phrases.push(format!(
                "{word} than the answer, by {:.0} codes on average where it differs",
                mean.abs()
            ));
        } else if lookup {
            // Said above.
        } else if references.reads_light {
            phrases.push(
                "neither darker nor brighter on average: the light falls in other places".into(),
            );
        } else {
            // No light at this step: the colours themselves differ.
            phrases.push(
                "neither darker nor brighter on average: the colours differ (the texture, the material's colour or its alpha)".into(),
            );
        }
        phrases
    }
}
