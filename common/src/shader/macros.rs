//! What the preprocessor will make of a shader, found before the driver runs it: how
//! far its `#define`s expand (a chain of `#define A2 A1 A1` doubles at each line, and a
//! driver expanding 40 of them runs out of memory and crashes the process), and where
//! its `#line` directives move the line numbers the compiler reports.

use std::collections::HashMap;
use std::path::Path;

use anyhow::{bail, Result};

/// The most text, in bytes, the shader's macros may expand to: far beyond any real
/// shader, far below what takes a compiler's memory.
pub const MOST_EXPANDED: f64 = 64.0 * 1024.0 * 1024.0;

/// Refuses a shader whose macros expand past [`MOST_EXPANDED`], naming the line of the
/// first use that does.
pub fn check(path: &Path, source: &str) -> Result<()> {
    let mut bodies: HashMap<&str, (&str, usize)> = HashMap::new();
    for (index, line) in source.lines().enumerate() {
        let Some(rest) = directive(line, "define") else {
            continue;
        };
        let name_end = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        let (name, mut body) = rest.split_at(name_end);
        if body.starts_with('(') {
            body = body.split_once(')').map_or("", |(_, b)| b); // the parameters
        }
        bodies.insert(name, (without_comment(body), index + 1));
    }
    if bodies.is_empty() {
        return Ok(());
    }
    let mut sizes: HashMap<&str, f64> = HashMap::new();
    let mut total = 0.0;
    for (index, line) in source.lines().enumerate() {
        if line.trim_start().starts_with('#') {
            continue;
        }
        for word in identifiers(without_comment(line)) {
            let size = expanded(word, &bodies, &mut sizes, &mut Vec::new());
            total += size;
            if total > MOST_EXPANDED {
                let defined = bodies
                    .get(word)
                    .map_or(String::new(), |(_, at)| format!(" (defined at line {at})"));
                bail!(
                    "{}:{}: `{word}`{defined} expands to about {size:.1e} bytes: the shader \
                     compiler would run out of memory or time on it (at most {} MiB of \
                     expanded text); check the `#define`s it is built from",
                    path.display(),
                    index + 1,
                    MOST_EXPANDED / (1024.0 * 1024.0)
                );
            }
        }
    }
    Ok(())
}

/// The bytes `word` expands to, with the sizes found so far; a macro met again inside
/// its own expansion stays as it is, as the preprocessor leaves it.
fn expanded<'a>(
    word: &'a str,
    bodies: &HashMap<&'a str, (&'a str, usize)>,
    sizes: &mut HashMap<&'a str, f64>,
    open: &mut Vec<&'a str>,
) -> f64 {
    if let Some(&size) = sizes.get(word) {
        return size;
    }
    let Some(&(body, _)) = bodies.get(word) else {
        return word.len() as f64 + 1.0;
    };
    if open.contains(&word) {
        return word.len() as f64 + 1.0;
    }
    open.push(word);
    let mut size = (body.len() as f64).max(1.0);
    for inner in identifiers(body) {
        size += expanded(inner, bodies, sizes, open) - inner.len() as f64;
    }
    open.pop();
    sizes.insert(word, size);
    size
}

fn identifiers(text: &str) -> impl Iterator<Item = &str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| w.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_'))
}

fn without_comment(text: &str) -> &str {
    text.split_once("//").map_or(text, |(code, _)| code)
}

/// The rest of a `#NAME …` line (spaces allowed after the `#`).
fn directive<'a>(line: &'a str, name: &str) -> Option<&'a str> {
    let rest = line.trim_start().strip_prefix('#')?.trim_start();
    let rest = rest.strip_prefix(name)?;
    rest.starts_with(char::is_whitespace)
        .then(|| rest.trim_start())
}

/// Each `#line N` as (the file's line it is on, N).
pub fn line_directives(source: &str) -> Vec<(u32, u32)> {
    (source.lines().enumerate())
        .filter_map(|(index, line)| {
            let number = directive(line, "line")?.split_whitespace().next()?;
            Some((index as u32 + 1, number.parse().ok()?))
        })
        .collect()
}

/// The file's line that the compiler calls `reported`, after the `#line` directives:
/// the line after a directive `#line N` is N. `None` when no directive moved it.
pub fn physical_line(directives: &[(u32, u32)], reported: u32, total: u32) -> Option<u32> {
    for (k, &(at, number)) in directives.iter().enumerate() {
        let end = directives.get(k + 1).map_or(total, |next| next.0 - 1);
        let physical = (at + 1) as i64 + reported as i64 - number as i64;
        if (at as i64 + 1..=end as i64).contains(&physical) {
            return Some(physical as u32);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_doubling_chain_is_refused_at_its_use_and_ordinary_macros_pass() {
        let mut bomb = String::from("#version 330\n#define A0 x\n");
        for n in 0..40 {
            bomb += &format!("#define A{} A{n} A{n}\n", n + 1);
        }
        bomb += "void main() { float y = A40; }\n";
        let error = check(Path::new("bomb.glsl"), &bomb)
            .unwrap_err()
            .to_string();
        assert!(error.starts_with("bomb.glsl:43: `A40`"), "{error}");
        assert!(error.contains("out of memory"), "{error}");
        let fine = "#define PI 3.14159\n#define TWO_PI (2.0 * PI)\n#define SQ(x) ((x) * (x))\n\
                    #define SELF SELF + 1\nfloat a = TWO_PI + SQ(PI) + SELF;\n";
        check(Path::new("fine.glsl"), fine).unwrap();
    }

    #[test]
    fn line_directives_map_back_to_the_files_lines() {
        let source = "#version 330\n#line 99999\nvoid main() {\n  oops;\n}\n";
        let directives = line_directives(source);
        assert_eq!(directives, [(2, 99999)]);
        assert_eq!(physical_line(&directives, 100000, 5), Some(4));
        assert_eq!(physical_line(&directives, 1, 5), None);
    }
}
