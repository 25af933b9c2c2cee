//! A small syntax highlighter for one line of GLSL or Rust, written as HTML with CSS
//! classes: `kw` keywords, `ty` types, `cm` comments, `nu` numbers, `pp` preprocessor
//! lines, `st` strings. It works line by line (a diff shows lines out of context), so a
//! `/* … */` comment spanning lines is only marked on the line where it starts.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Language {
    Glsl,
    Rust,
}

const GLSL_KEYWORDS: &[&str] = &[
    "in",
    "out",
    "inout",
    "uniform",
    "layout",
    "const",
    "if",
    "else",
    "for",
    "while",
    "do",
    "return",
    "break",
    "continue",
    "discard",
    "struct",
    "true",
    "false",
    "flat",
    "smooth",
    "precision",
    "highp",
    "mediump",
    "lowp",
];

const GLSL_TYPES: &[&str] = &[
    "void",
    "bool",
    "int",
    "uint",
    "float",
    "vec2",
    "vec3",
    "vec4",
    "ivec2",
    "ivec3",
    "ivec4",
    "uvec2",
    "uvec3",
    "uvec4",
    "bvec2",
    "bvec3",
    "bvec4",
    "mat2",
    "mat3",
    "mat4",
    "sampler2D",
    "sampler3D",
    "samplerCube",
    "sampler2DShadow",
];

const RUST_KEYWORDS: &[&str] = &[
    "as", "const", "crate", "dyn", "else", "enum", "false", "fn", "for", "if", "impl", "in", "let",
    "loop", "match", "mod", "move", "mut", "pub", "ref", "return", "self", "Self", "static",
    "struct", "super", "trait", "true", "type", "unsafe", "use", "where", "while",
];

const RUST_TYPES: &[&str] = &[
    "bool", "char", "f32", "f64", "i32", "i64", "u8", "u32", "u64", "usize", "str",
];

/// The line as HTML: escaped, with `<span class="…">` around the highlighted parts.
pub fn highlight_line(line: &str, language: Language) -> String {
    let mut html = String::with_capacity(line.len() * 2);
    if language == Language::Glsl && line.trim_start().starts_with('#') {
        span(&mut html, "pp", line);
        return html;
    }
    let mut rest = line;
    while let Some(c) = rest.chars().next() {
        let length = if rest.starts_with("//") {
            span(&mut html, "cm", rest);
            rest.len()
        } else if rest.starts_with("/*") {
            let length = rest.find("*/").map_or(rest.len(), |end| end + 2);
            span(&mut html, "cm", &rest[..length]);
            length
        } else if c == '"' {
            let length = string_length(rest);
            span(&mut html, "st", &rest[..length]);
            length
        } else if c.is_ascii_digit() {
            let length = word_length(rest);
            span(&mut html, "nu", &rest[..length]);
            length
        } else if c.is_alphabetic() || c == '_' {
            let length = word_length(rest);
            let word = &rest[..length];
            match word_class(word, language) {
                Some(class) => span(&mut html, class, word),
                None => escape_into(&mut html, word),
            }
            length
        } else {
            escape_into(&mut html, &rest[..c.len_utf8()]);
            c.len_utf8()
        };
        rest = &rest[length..];
    }
    html
}

fn word_class(word: &str, language: Language) -> Option<&'static str> {
    let (keywords, types) = match language {
        Language::Glsl => (GLSL_KEYWORDS, GLSL_TYPES),
        Language::Rust => (RUST_KEYWORDS, RUST_TYPES),
    };
    if keywords.contains(&word) {
        Some("kw")
    } else if types.contains(&word) {
        Some("ty")
    } else if language == Language::Rust && word.starts_with(|c: char| c.is_ascii_uppercase()) {
        // Rust names types in CamelCase; constants are all capitals and stay plain.
        let is_constant = word.chars().all(|c| !c.is_ascii_lowercase());
        (!is_constant).then_some("ty")
    } else {
        None
    }
}

/// An identifier or a number such as `1.0`, `5.0f` or `0x1F`.
fn word_length(text: &str) -> usize {
    let numeric = text.starts_with(|c: char| c.is_ascii_digit());
    text.find(|c: char| !(c.is_alphanumeric() || c == '_' || (numeric && c == '.')))
        .unwrap_or(text.len())
}

/// A string literal from its opening quote to its closing one (or the end of the line).
fn string_length(text: &str) -> usize {
    let mut escaped = false;
    for (index, c) in text.char_indices().skip(1) {
        match c {
            '\\' if !escaped => escaped = true,
            '"' if !escaped => return index + 1,
            _ => escaped = false,
        }
    }
    text.len()
}

fn span(html: &mut String, class: &str, text: &str) {
    html.push_str("<span class=\"");
    html.push_str(class);
    html.push_str("\">");
    escape_into(html, text);
    html.push_str("</span>");
}

pub fn escape_into(html: &mut String, text: &str) {
    for c in text.chars() {
        match c {
            '&' => html.push_str("&amp;"),
            '<' => html.push_str("&lt;"),
            '>' => html.push_str("&gt;"),
            '"' => html.push_str("&quot;"),
            _ => html.push(c),
        }
    }
}

pub fn escape(text: &str) -> String {
    let mut html = String::with_capacity(text.len());
    escape_into(&mut html, text);
    html
}

#[cfg(test)]
mod unit_tests {
    use super::*;

    #[test]
    fn glsl_keywords_types_numbers_and_comments() {
        let html = highlight_line(
            "uniform vec3 c; float x = 1.0 * v2f_a; // a < b",
            Language::Glsl,
        );
        assert_eq!(
            html,
            "<span class=\"kw\">uniform</span> <span class=\"ty\">vec3</span> c; \
             <span class=\"ty\">float</span> x = <span class=\"nu\">1.0</span> * v2f_a; \
             <span class=\"cm\">// a &lt; b</span>"
        );
    }

    #[test]
    fn glsl_preprocessor_line() {
        assert_eq!(
            highlight_line("#version 330", Language::Glsl),
            "<span class=\"pp\">#version 330</span>"
        );
    }

    #[test]
    fn rust_types_strings_and_constants() {
        let html = highlight_line("let s: Step = f(\"a\\\"b\", TU_ENV_MAP);", Language::Rust);
        assert_eq!(
            html,
            "<span class=\"kw\">let</span> s: <span class=\"ty\">Step</span> = \
             f(<span class=\"st\">&quot;a\\&quot;b&quot;</span>, TU_ENV_MAP);"
        );
    }
}
