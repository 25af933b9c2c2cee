//! Which step a file's name is about, and the order students are listed in.

use std::cmp::Ordering;

/// How a file's name relates to a step's `stepNN_name.glsl`, best first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Relation {
    /// The step's file name, exactly.
    Exact,
    /// The same name in other capitals (`Step05_Specular.glsl`).
    OtherCase,
    /// `step` and the step's number (`step5_specular.glsl`, `step05_specular.glsl.bak`,
    /// `lab4/step05_phong.txt`).
    StepNumber,
    /// The number alone or the section's word (`05.glsl`, `specular.glsl`).
    NumberOrWord,
    /// A few letters off (`step05_speculer.glsl`).
    Typo,
}

/// How `name` (a file name, no folder) relates to step `number` named `step`, if at
/// all; never when the name holds another step's number.
pub fn relation(name: &str, step: &str, number: usize) -> Option<Relation> {
    let exact = format!("{step}.glsl");
    if name == exact {
        return Some(Relation::Exact);
    }
    let lower = name.to_lowercase();
    if lower == exact {
        return Some(Relation::OtherCase);
    }
    // `.step05_specular.glsl.swp` (an editor's) and `step05_specular.glsl.bak` are
    // about the step: the stem is what comes before the first dot after any leading.
    let stem = lower.trim_start_matches('.');
    let stem = stem.split('.').next().unwrap_or_default();
    if stem.is_empty() {
        return None;
    }
    let word = step.split_once('_').map_or("", |(_, word)| word);
    let letters: String = stem.chars().filter(char::is_ascii_alphabetic).collect();
    let letters = letters.replacen("step", "", 1);
    let typo = || (strsim::levenshtein(stem, step) <= 2).then_some(Relation::Typo);
    match file_number(stem) {
        Some((n, _)) if n != number => None,
        Some((_, true)) => Some(Relation::StepNumber),
        Some(_) if letters.is_empty() || letters.contains(word) => Some(Relation::NumberOrWord),
        None if !word.is_empty() && letters == word => Some(Relation::NumberOrWord),
        _ => typo(),
    }
}

/// The step number a stem names: the digits after `step` (`lab4_step05` → 5, said
/// with `true`), else its first digits (`05` → 5).
fn file_number(stem: &str) -> Option<(usize, bool)> {
    let digits = |text: &str| -> Option<usize> {
        let run: String = text.chars().take_while(char::is_ascii_digit).collect();
        run.parse().ok()
    };
    for (at, _) in stem.match_indices("step") {
        let rest = stem[at + 4..].trim_start_matches(['_', '-', ' ']);
        if let Some(n) = digits(rest) {
            return Some((n, true));
        }
    }
    let first = stem.find(|c: char| c.is_ascii_digit())?;
    digits(&stem[first..]).map(|n| (n, false))
}

/// The order of student names on the page: letters before their accents and case
/// (`Émile` beside `emma`, `Øyvind` among the o's), numbers by value (`student2`
/// before `student10`); names equal so are ordered by their own text.
pub fn student_order(a: &str, b: &str) -> Ordering {
    natural(&fold(a), &fold(b)).then_with(|| a.cmp(b))
}

/// The name as plain lower-case ASCII letters and digits where it has them.
fn fold(name: &str) -> String {
    deunicode::deunicode(name).to_lowercase()
}

/// Compares text by runs: digits by their value, the rest by character.
fn natural(a: &str, b: &str) -> Ordering {
    let (mut a, mut b) = (a, b);
    loop {
        match (a.chars().next(), b.chars().next()) {
            (None, None) => return Ordering::Equal,
            (None, Some(_)) => return Ordering::Less,
            (Some(_), None) => return Ordering::Greater,
            (Some(x), Some(y)) if x.is_ascii_digit() && y.is_ascii_digit() => {
                let (x, rest_a) = split_digits(a);
                let (y, rest_b) = split_digits(b);
                // By value, leading zeros aside: compare the lengths, then the digits.
                let (x0, y0) = (x.trim_start_matches('0'), y.trim_start_matches('0'));
                let order = (x0.len().cmp(&y0.len()))
                    .then_with(|| x0.cmp(y0))
                    .then_with(|| x.len().cmp(&y.len()));
                if order != Ordering::Equal {
                    return order;
                }
                (a, b) = (rest_a, rest_b);
            }
            (Some(x), Some(y)) => {
                if x != y {
                    return x.cmp(&y);
                }
                (a, b) = (&a[x.len_utf8()..], &b[y.len_utf8()..]);
            }
        }
    }
}

fn split_digits(text: &str) -> (&str, &str) {
    let end = text
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(text.len());
    text.split_at(end)
}

#[cfg(test)]
mod unit_tests {
    use super::*;

    #[test]
    fn names_near_a_step_and_names_of_another() {
        let r = |name| relation(name, "step05_specular", 5);
        assert_eq!(r("step05_specular.glsl"), Some(Relation::Exact));
        assert_eq!(r("Step05_Specular.glsl"), Some(Relation::OtherCase));
        assert_eq!(r("step5_specular.glsl"), Some(Relation::StepNumber));
        assert_eq!(r("step05_specular.glsl.bak"), Some(Relation::StepNumber));
        assert_eq!(r("step05_specular (1).glsl"), Some(Relation::StepNumber));
        assert_eq!(r("lab4_step05.glsl"), Some(Relation::StepNumber));
        assert_eq!(r(".step05_specular.glsl.swp"), Some(Relation::StepNumber));
        assert_eq!(r("step5.glsl"), Some(Relation::StepNumber));
        assert_eq!(r("05.glsl"), Some(Relation::NumberOrWord));
        assert_eq!(r("specular.glsl"), Some(Relation::NumberOrWord));
        assert!(r("stepO5_specular.glsl").is_some());
        assert_eq!(r("step04_ambient.glsl"), None);
        assert_eq!(r("step50_specular.glsl"), None);
        assert_eq!(r("README.txt"), None);
        assert_eq!(r(".DS_Store"), None);
    }

    #[test]
    fn students_sort_by_letter_then_number_whatever_the_case_or_accent() {
        let mut names = vec![
            "Zoë",
            "student10",
            "emma",
            "Émile",
            "aiko",
            "student2",
            "Øyvind",
            "Bob",
            "ben",
        ];
        names.sort_by(|a, b| student_order(a, b));
        assert_eq!(
            names,
            [
                "aiko",
                "ben",
                "Bob",
                "Émile",
                "emma",
                "Øyvind",
                "student2",
                "student10",
                "Zoë"
            ]
        );
    }
}
