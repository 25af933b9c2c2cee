//! A picture equal to the previous step's from a shader that is not the previous step's.
//! "This section's change is missing" is then untrue: the student wrote something, and
//! what it computes adds nothing (a term that is zero everywhere, e.g. with the eye
//! direction reversed). So the name says that the term adds nothing, and where it should
//! be largest. Only a shader whose code, without comments and whitespace, is the
//! previous step's keeps "this section's change is missing": nothing was written.

use super::{Difference, Verdict};
use crate::exercise::references::References;

/// A shader's code: its text without comments and whitespace.
pub fn code(source: &str) -> String {
    let mut out = String::new();
    let mut rest = source;
    while !rest.is_empty() {
        if let Some(after) = rest.strip_prefix("//") {
            rest = after.find('\n').map_or("", |end| &after[end..]);
        } else if let Some(after) = rest.strip_prefix("/*") {
            rest = after.find("*/").map_or("", |end| &after[end + 2..]);
        } else {
            let c = rest.chars().next().unwrap_or(' ');
            if !c.is_whitespace() {
                out.push(c);
            }
            rest = &rest[c.len_utf8()..];
        }
    }
    out
}

/// Renames a "previous step" verdict for a shader that is not the previous step's, and
/// says where the section's term should show most.
pub fn note(verdict: &mut Verdict, references: &References, source: &str) {
    let Some(looks) = verdict.looks_like.as_mut() else {
        return;
    };
    if !looks.candidate.previous_step || code(source) == code(&looks.candidate.source) {
        return;
    }
    let Some((_, previous)) = references.candidates.iter().find(|(c, _)| c.previous_step) else {
        return;
    };
    let name = (looks.candidate.path.parent())
        .and_then(std::path::Path::parent)
        .and_then(std::path::Path::file_name)
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let everywhere = looks.matching_views == verdict.views.len();
    looks.candidate.title = if everywhere {
        format!("the previous step's picture ({name}): this section's term adds nothing anywhere")
    } else {
        format!(
            "the previous step's picture ({name}), nearly: this section's term adds next to \
             nothing ({} of {} views show the previous step's picture)",
            looks.matching_views,
            verdict.views.len()
        )
    };
    if let Some(nearest) = verdict.nearest.as_mut() {
        nearest.candidate.title = looks.candidate.title.clone();
    }
    verdict.unchanged = largest(references, previous).map(|(view, x, y)| {
        let (width, height) = references.expected[view].dimensions();
        format!(
            "Your shader is not the previous step's, yet this section's term is {} everywhere \
             (or not computed): it should be largest in the view `{}`, around pixel \
             ({x}, {y}), {} of the picture.",
            if everywhere { "zero" } else { "next to zero" },
            references.views[view].name,
            region(x, y, width, height)
        )
    });
}

/// Where the step's picture differs most from the previous step's: the view with the
/// largest mean difference, and in it the pixel with the largest summed difference.
fn largest(references: &References, previous: &[image::RgbImage]) -> Option<(usize, u32, u32)> {
    let view = (0..references.expected.len().min(previous.len())).max_by(|&a, &b| {
        let mean = |i: usize| Difference::of(&references.expected[i], &previous[i]).mean;
        mean(a).total_cmp(&mean(b))
    })?;
    let (expected, previous) = (&references.expected[view], &previous[view]);
    let mut best = (0u32, 0u32, 0u32);
    for (x, y, p) in expected.enumerate_pixels() {
        let q = previous.get_pixel(x, y);
        let sum: u32 = (0..3).map(|c| p[c].abs_diff(q[c]) as u32).sum();
        if sum > best.0 {
            best = (sum, x, y);
        }
    }
    (best.0 > 0).then_some((view, best.1, best.2))
}

/// The part of a `width` × `height` picture a pixel is in, in words.
fn region(x: u32, y: u32, width: u32, height: u32) -> &'static str {
    let third = |v: u32, of: u32| (v * 3 / of.max(1)).min(2) as usize;
    [
        ["the top left", "the top middle", "the top right"],
        ["the middle left", "the centre", "the middle right"],
        ["the bottom left", "the bottom middle", "the bottom right"],
    ][third(y, height)][third(x, width)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn code_leaves_out_comments_and_whitespace() {
        let a = "void main() {\n  // the colour\n  x = 1.0; /* one */\n}\n";
        assert_eq!(code(a), "voidmain(){x=1.0;}");
        assert_eq!(code("a // to the end"), "a");
        assert_eq!(code("a /* never closed"), "a");
        assert_ne!(code("x = a;"), code("x = b;"));
    }

    #[test]
    fn regions_are_named_by_thirds() {
        assert_eq!(region(0, 0, 384, 256), "the top left");
        assert_eq!(region(192, 128, 384, 256), "the centre");
        assert_eq!(region(383, 255, 384, 256), "the bottom right");
    }
}
