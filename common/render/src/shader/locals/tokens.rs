//! The tokens of a GLSL text: words, numbers and operators with their byte offsets and
//! lines, outside comments and preprocessor lines.

#[derive(Clone, Copy, Debug)]
pub(super) struct Token<'a> {
    pub text: &'a str,
    pub start: usize,
    pub line: u32,
}

impl Token<'_> {
    pub fn end(&self) -> usize {
        self.start + self.text.len()
    }
    pub fn is_ident(&self) -> bool {
        (self.text.as_bytes().first()).is_some_and(|b| b.is_ascii_alphabetic() || *b == b'_')
    }
}

const OPERATORS: [&str; 20] = [
    "<<=", ">>=", "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "++", "--", "==", "!=", "<=",
    ">=", "&&", "||", "^^", "<<",
];

/// GLSL's words that begin a statement or qualify a type, never a type or a variable.
pub(super) const KEYWORDS: [&str; 22] = [
    "return",
    "break",
    "continue",
    "discard",
    "if",
    "else",
    "for",
    "while",
    "do",
    "switch",
    "case",
    "default",
    "const",
    "in",
    "out",
    "inout",
    "uniform",
    "highp",
    "mediump",
    "lowp",
    "precise",
    "invariant",
];

/// The tokens of `source` outside comments and preprocessor lines.
pub(super) fn tokens(source: &str) -> Vec<Token<'_>> {
    let bytes = source.as_bytes();
    let mut out = Vec::new();
    let (mut i, mut line, mut line_start) = (0, 1u32, true);
    while i < bytes.len() {
        let b = bytes[i];
        let next = bytes.get(i + 1).copied();
        if b == b'\n' {
            (line, line_start, i) = (line + 1, true, i + 1);
        } else if b.is_ascii_whitespace() {
            i += 1;
        } else if b == b'/' && next == Some(b'/') {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
        } else if b == b'/' && next == Some(b'*') {
            i += 2;
            while i < bytes.len() && !(bytes[i] == b'*' && bytes.get(i + 1) == Some(&b'/')) {
                line += (bytes[i] == b'\n') as u32;
                i += 1;
            }
            i = (i + 2).min(bytes.len());
        } else if b == b'#' && line_start {
            // A directive, with its continuation lines.
            while i < bytes.len() && bytes[i] != b'\n' {
                if bytes[i] == b'\\' && bytes.get(i + 1) == Some(&b'\n') {
                    line += 1;
                    i += 1;
                }
                i += 1;
            }
        } else {
            line_start = false;
            let start = i;
            if b.is_ascii_alphanumeric()
                || b == b'_'
                || (b == b'.' && next.is_some_and(|n| n.is_ascii_digit()))
            {
                let number = !(b.is_ascii_alphabetic() || b == b'_');
                while i < bytes.len() {
                    let c = bytes[i];
                    let exponent_sign =
                        number && (c == b'+' || c == b'-') && matches!(bytes[i - 1], b'e' | b'E');
                    if c.is_ascii_alphanumeric()
                        || c == b'_'
                        || (number && c == b'.')
                        || exponent_sign
                    {
                        i += 1;
                    } else {
                        break;
                    }
                }
            } else if b >= 0x80 {
                while i < bytes.len() && bytes[i] >= 0x80 {
                    i += 1;
                }
            } else {
                let rest = &source[i..];
                i += (OPERATORS.iter().find(|op| rest.starts_with(**op))).map_or(1, |op| op.len());
            }
            out.push(Token {
                text: &source[start..i],
                start,
                line,
            });
        }
    }
    out
}

/// The index of the bracket that closes the one at `open` (`(`/`)`, `{`/`}`, `[`/`]`).
pub(super) fn closing(tokens: &[Token], open: usize) -> Option<usize> {
    let (o, c) = match tokens.get(open)?.text {
        "(" => ("(", ")"),
        "{" => ("{", "}"),
        "[" => ("[", "]"),
        _ => return None,
    };
    let mut depth = 0usize;
    for (i, t) in tokens.iter().enumerate().skip(open) {
        if t.text == o {
            depth += 1;
        } else if t.text == c {
            depth -= 1;
            if depth == 0 {
                return Some(i);
            }
        }
    }
    None
}
