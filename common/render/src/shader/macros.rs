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

/// A macro: its parameters (none for an object-like one), its body, its line.
struct Macro<'a> {
    parameters: Vec<&'a str>,
    function: bool,
    body: &'a str,
    line: usize,
}

/// An expansion's size as `constant + per_argument × (the largest argument's size)`,
/// in bytes: enough to bound how a macro grows when its uses nest (`F(F(F(x)))`) or
/// its body uses another macro more than once (`#define A2 A1 A1`).
#[derive(Clone, Copy, Default)]
struct Size {
    constant: f64,
    per_argument: f64,
}

/// Refuses a shader whose macros expand past [`MOST_EXPANDED`], naming the line of the
/// first use that does.
pub fn refuse_over_expanded(path: &Path, source: &str) -> Result<()> {
    let mut macros: HashMap<&str, Macro> = HashMap::new();
    for (index, line) in source.lines().enumerate() {
        let Some(rest) = directive(line, "define") else {
            continue;
        };
        let name_end = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        let (name, mut body) = rest.split_at(name_end);
        let mut parameters = Vec::new();
        let function = body.starts_with('(');
        if function {
            let (list, rest) = body[1..].split_once(')').unwrap_or(("", ""));
            parameters = list.split(',').map(str::trim).collect();
            body = rest;
        }
        let (body, line) = (without_comment(body), index + 1);
        macros.insert(
            name,
            Macro {
                parameters,
                function,
                body,
                line,
            },
        );
    }
    if macros.is_empty() {
        return Ok(());
    }
    let mut sizes = HashMap::new();
    let mut total = 0.0;
    for (index, line) in source.lines().enumerate() {
        if line.trim_start().starts_with('#') {
            continue;
        }
        let tokens = tokens(without_comment(line));
        let size = measure(&tokens, &[], &macros, &mut sizes, &mut Vec::new()).constant;
        total += size;
        if total > MOST_EXPANDED {
            let used = (tokens.iter())
                .find(|t| macros.contains_key(*t))
                .copied()
                .unwrap_or("");
            let defined = macros
                .get(used)
                .map_or(String::new(), |m| format!(" (defined at line {})", m.line));
            let size = match size.is_finite() {
                true => format!("about {size:.1e}"),
                false => "more than 1e308".to_string(),
            };
            bail!(
                "{}:{}: `{used}`{defined} expands to {size} bytes: the shader \
                 compiler would run out of memory or time on it (at most {} MiB of \
                 expanded text); check the `#define`s it is built from",
                path.display(),
                index + 1,
                MOST_EXPANDED / (1024.0 * 1024.0)
            );
        }
    }
    Ok(())
}

/// The size of `tokens` expanded, inside a macro with these `parameters`.
fn measure<'a>(
    tokens: &[&'a str],
    parameters: &[&str],
    macros: &HashMap<&'a str, Macro<'a>>,
    sizes: &mut HashMap<&'a str, Size>,
    open: &mut Vec<&'a str>,
) -> Size {
    let mut size = Size::default();
    let mut i = 0;
    while i < tokens.len() {
        let token = tokens[i];
        i += 1;
        if parameters.contains(&token) {
            size.per_argument += 1.0;
            continue;
        }
        let Some(m) = macros.get(token).filter(|_| !open.contains(&token)) else {
            size.constant += token.len() as f64;
            continue;
        };
        let own = match sizes.get(token) {
            Some(&own) => own,
            None => {
                open.push(token);
                let own = measure(&self::tokens(m.body), &m.parameters, macros, sizes, open);
                open.pop();
                sizes.insert(token, own);
                own
            }
        };
        if !m.function || tokens.get(i) != Some(&"(") {
            size.constant += own.constant;
            continue;
        }
        // The arguments, to the matching `)`: the largest of them stands for all.
        let mut depth = 0;
        let mut arguments = vec![Vec::new()];
        for &t in &tokens[i + 1..] {
            i += 1;
            match t {
                "(" => depth += 1,
                ")" if depth == 0 => break,
                ")" => depth -= 1,
                "," if depth == 0 => {
                    arguments.push(Vec::new());
                    continue;
                }
                _ => {}
            }
            arguments.last_mut().expect("one at least").push(t);
        }
        i += 1;
        let mut largest = Size::default();
        for argument in &arguments {
            let s = measure(argument, parameters, macros, sizes, open);
            largest.constant = largest.constant.max(s.constant);
            largest.per_argument = largest.per_argument.max(s.per_argument);
        }
        size.constant += own.constant + times(own.per_argument, largest.constant);
        size.per_argument += times(own.per_argument, largest.per_argument);
    }
    size
}

/// `a × b`, with no argument (0) making nothing even of an unbounded size.
fn times(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        0.0
    } else {
        a * b
    }
}

/// Identifiers, `(`, `)`, `,`, and runs of anything else, as the preprocessor sees them.
fn tokens(text: &str) -> Vec<&str> {
    let mut tokens = Vec::new();
    let mut rest = text.trim();
    while let Some(first) = rest.chars().next() {
        let end = if first.is_ascii_alphanumeric() || first == '_' {
            rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        } else if matches!(first, '(' | ')' | ',') {
            Some(1)
        } else {
            rest.find(|c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '(' | ')' | ','))
        }
        .unwrap_or(rest.len());
        tokens.push(rest[..end].trim());
        rest = &rest[end..];
    }
    tokens.retain(|t| !t.is_empty());
    tokens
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
        let error = refuse_over_expanded(Path::new("bomb.glsl"), &bomb)
            .unwrap_err()
            .to_string();
        assert!(error.starts_with("bomb.glsl:43: `A40`"), "{error}");
        assert!(error.contains("out of memory"), "{error}");
        let fine = "#define PI 3.14159\n#define TWO_PI (2.0 * PI)\n#define SQ(x) ((x) * (x))\n\
                    #define SELF SELF + 1\nfloat a = TWO_PI + SQ(PI) + SELF;\n";
        refuse_over_expanded(Path::new("fine.glsl"), fine).unwrap();
    }

    #[test]
    fn nested_and_chained_function_macros_are_refused() {
        let nested = format!(
            "#define F(x) x x\nfloat a = {}1.0{};\n",
            "F(".repeat(40),
            ")".repeat(40)
        );
        let error = refuse_over_expanded(Path::new("n.glsl"), &nested)
            .unwrap_err()
            .to_string();
        assert!(
            error.starts_with("n.glsl:2: `F` (defined at line 1)"),
            "{error}"
        );
        let mut chained = String::from("#define F0(x) x x\n");
        for n in 0..30 {
            chained += &format!("#define F{}(x) F{n}(F{n}(x))\n", n + 1);
        }
        chained += "float a = F30(1.0);\n";
        let error = refuse_over_expanded(Path::new("c.glsl"), &chained)
            .unwrap_err()
            .to_string();
        assert!(error.starts_with("c.glsl:32: `F30`"), "{error}");
        let fine = format!(
            "#define SQ(x) ((x) * (x))\n#define MIX(a, b) mix(a, b, 0.5)\nfloat a = {}1.0{};\n\
             float b = MIX(SQ(2.0), SQ(SQ(3.0)));\n",
            "SQ(".repeat(8),
            ")".repeat(8)
        );
        refuse_over_expanded(Path::new("fine.glsl"), &fine).unwrap();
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
