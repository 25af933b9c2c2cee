//! The local variables of a fragment shader's `main`, found in its text, and for each a
//! copy of the shader that writes that variable out instead of the colour (the lab's
//! §2: write a quantity out to debug it), so that the GPU's value of a student's own
//! terms can be read at one pixel.
//!
//! Not a GLSL parser: a tokenizer that knows comments, preprocessor lines and brackets,
//! enough to find declarations (`vec3 name = …;`, `float a, b;`) and the statements
//! that leave a block. The copy is the student's text with insertions on the same
//! lines, so a compiler's message about it names the student's lines. Their `main` is
//! renamed and called from a new one, which writes out what the copy captured: the
//! variable's value each time control leaves the variable's block (at its end, or at a
//! `return`, `break` or `continue` inside it). So a variable declared first and
//! assigned later, assigned only in a branch, or set by a helper's `out` parameter is
//! read as the shader left it; one whose block did not run at the pixel is told apart.

/// What the copy writes where a variable was not captured: no shader's value.
pub const NOT_CAPTURED: f32 = -1.0e30;

/// The name the copy gives the student's `main`, and the variable it captures into.
const RENAMED_MAIN: &str = "shadingLabStudentMain_";
const CAPTURED: &str = "shadingLabCaptured_";

mod tokens;

use tokens::{closing, tokens, Token, KEYWORDS};

/// A local variable of `main`.
#[derive(Clone, Debug, PartialEq)]
pub struct Local {
    pub name: String,
    /// Its type as written (`vec3`, `float`, or a struct's name).
    pub ty: String,
    /// The line of its declaration, from 1.
    pub line: u32,
    /// How many components it has (1 to 4); `None` when it cannot be written out.
    pub components: Option<usize>,
    /// Why it cannot be written out (a matrix, an array, a struct), if it cannot.
    pub unwritable: Option<String>,
    /// Byte offset just after its declaration, and its block's index.
    declared_end: usize,
    block: usize,
}

impl Local {
    /// How many copies write it out: a vec4 needs two (three channels each).
    pub fn parts(&self) -> usize {
        match self.components {
            Some(4) => 2,
            Some(_) => 1,
            None => 0,
        }
    }
}

/// A shader's `main` as far as the copies need it.
#[derive(Clone, Debug)]
pub struct Locals {
    pub locals: Vec<Local>,
    /// The name of the colour output the new `main` writes.
    pub output: String,
    /// Byte ranges of each `main` identifier, renamed in the copies.
    mains: Vec<(usize, usize)>,
    /// Where the captured variable is declared: before `main`'s definition.
    global_at: usize,
    /// The offset of each block's closing brace, by block index (0 is `main`'s body).
    block_ends: Vec<usize>,
    /// `return`, `break` and `continue` statements in `main`: byte ranges.
    exits: Vec<(usize, usize)>,
}

/// The components of a type the copy can write out, or why it cannot.
fn components_of(ty: &str) -> Result<usize, String> {
    let n = |s: &str| s.parse::<usize>().ok().filter(|n| (2..=4).contains(n));
    match ty {
        "float" | "int" | "uint" | "bool" | "double" => Ok(1),
        _ => {
            let size = ["vec", "ivec", "uvec", "bvec", "dvec"]
                .iter()
                .find_map(|p| ty.strip_prefix(p).and_then(n));
            match size {
                Some(size) => Ok(size),
                None if ty.starts_with("mat") || ty.starts_with("dmat") => {
                    Err("a matrix: a colour has room for one vector".into())
                }
                None if ty.contains("sampler") => Err("a sampler, not a value".into()),
                None => Err(format!("of type `{ty}`, which is not a number or a vector")),
            }
        }
    }
}

/// Finds `main` and its locals in `source`; an error in words where there is none.
pub fn parse(source: &str) -> Result<Locals, String> {
    let tokens = tokens(source);
    let mut depth = 0usize;
    let mut main = None;
    let mut mains = Vec::new();
    let mut outputs = Vec::new();
    let mut statement: Vec<&str> = Vec::new();
    for (i, t) in tokens.iter().enumerate() {
        if t.text == "main" {
            mains.push((t.start, t.end()));
        }
        match t.text {
            "{" => depth += 1,
            "}" => depth = depth.saturating_sub(1),
            _ => {}
        }
        if depth == 0 && t.text == "main" && main.is_none() {
            let close = tokens
                .get(i + 1)
                .filter(|t| t.text == "(")
                .and_then(|_| closing(&tokens, i + 1));
            if let Some(close) = close.filter(|&c| tokens.get(c + 1).is_some_and(|t| t.text == "{"))
            {
                main = Some((i, close + 1));
            }
        }
        // A global `out` declaration: `layout(…) out vec4 name;`.
        if depth == 0 && t.text == ";" {
            let mut parens = 0i32;
            let mut is_out = false;
            for word in &statement {
                match *word {
                    "(" => parens += 1,
                    ")" => parens -= 1,
                    "out" if parens == 0 => is_out = true,
                    _ => {}
                }
            }
            let name = statement.iter().rev().find(|w| {
                w.chars()
                    .next()
                    .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            });
            if let (true, Some(name)) = (is_out, name) {
                outputs.push(name.to_string());
            }
            statement.clear();
        } else if depth == 0 && !matches!(t.text, "{" | "}") {
            statement.push(t.text);
        } else if depth == 0 {
            statement.clear();
        }
    }
    let Some((name_at, open)) = main else {
        return Err("no `void main()` with a body".into());
    };
    let output = (outputs.iter().find(|o| *o == "fragmentColor"))
        .or(outputs.first())
        .cloned()
        .ok_or("no `out vec4` colour output")?;
    let close = closing(&tokens, open).ok_or("`main` has no closing `}`")?;
    let global_at = match name_at.checked_sub(1).map(|i| tokens[i]) {
        Some(t) if t.text == "void" => t.start,
        _ => tokens[name_at].start,
    };
    let mut locals = Locals {
        locals: Vec::new(),
        output,
        mains,
        global_at,
        block_ends: vec![tokens[close].start],
        exits: Vec::new(),
    };
    scan_body(&tokens[open + 1..close], &mut locals);
    Ok(locals)
}

/// Walks `main`'s body: its declarations, blocks and exits.
fn scan_body(tokens: &[Token], locals: &mut Locals) {
    let mut blocks = vec![0usize];
    let mut i = 0;
    let mut start = true;
    // Indices of `)` that end a control statement's header: a statement follows.
    let mut headers: Vec<usize> = Vec::new();
    while i < tokens.len() {
        let t = tokens[i];
        if start {
            start = false;
            if matches!(t.text, "return" | "break" | "continue") {
                if let Some(end) = statement_end(tokens, i) {
                    locals.exits.push((t.start, tokens[end].end()));
                    i = end + 1;
                    start = true;
                    continue;
                }
            }
            if let Some(end) = declaration(tokens, i, *blocks.last().unwrap_or(&0), locals) {
                i = end + 1;
                start = true;
                continue;
            }
        }
        match t.text {
            "{" => {
                locals.block_ends.push(0);
                blocks.push(locals.block_ends.len() - 1);
                start = true;
            }
            "}" => {
                if let Some(block) = blocks.pop().filter(|&b| b != 0) {
                    locals.block_ends[block] = t.start;
                }
                start = true;
            }
            ";" | "else" | "do" => start = true,
            "if" | "for" | "while" | "switch" => {
                if let Some(close) = tokens
                    .get(i + 1)
                    .filter(|t| t.text == "(")
                    .and_then(|_| closing(tokens, i + 1))
                {
                    headers.push(close);
                    if t.text == "for" {
                        // A loop counter declared in the header is not one of main's terms.
                        i = close;
                        start = true;
                        headers.pop();
                    }
                }
            }
            ")" if headers.last() == Some(&i) => {
                headers.pop();
                start = true;
            }
            // Past the brackets of an expression; a header's are walked for their end.
            "(" if !headers.contains(&closing(tokens, i).unwrap_or(usize::MAX)) => {
                if let Some(close) = closing(tokens, i) {
                    i = close;
                }
            }
            _ => {}
        }
        i += 1;
    }
}

/// The index of the `;` that ends the statement starting at `from`, outside brackets.
fn statement_end(tokens: &[Token], from: usize) -> Option<usize> {
    let mut i = from;
    while i < tokens.len() {
        match tokens[i].text {
            ";" => return Some(i),
            "(" | "[" => i = closing(tokens, i)?,
            "{" | "}" => return None,
            _ => {}
        }
        i += 1;
    }
    None
}

/// A declaration statement at `from` (`const vec3 a = …, b;`): adds its variables to
/// `locals` and returns the index of its `;`; `None` when it is not one.
fn declaration(tokens: &[Token], from: usize, block: usize, locals: &mut Locals) -> Option<usize> {
    let mut i = from;
    while tokens
        .get(i)
        .is_some_and(|t| matches!(t.text, "const" | "highp" | "mediump" | "lowp" | "precise"))
    {
        i += 1;
    }
    let ty = tokens.get(i)?;
    let first = tokens.get(i + 1)?;
    let is_name = |t: &Token| t.is_ident() && !KEYWORDS.contains(&t.text);
    if !is_name(ty) || !is_name(first) || ty.text == "void" {
        return None;
    }
    let end = statement_end(tokens, i)?;
    let mut found = Vec::new();
    let mut j = i + 1;
    while j < end {
        let name = tokens[j];
        if !is_name(&name) {
            return None;
        }
        let array = tokens.get(j + 1).is_some_and(|t| t.text == "[");
        let components = components_of(ty.text);
        let unwritable = match (array, &components) {
            (true, _) => Some("an array: a colour has room for one value".to_string()),
            (false, Err(why)) => Some(why.clone()),
            (false, Ok(_)) => None,
        };
        found.push(Local {
            name: name.text.to_string(),
            ty: ty.text.to_string(),
            line: name.line,
            components: components.ok().filter(|_| unwritable.is_none()),
            unwritable,
            declared_end: tokens[end].end(),
            block,
        });
        // On to the next declarator, past this one's initializer.
        j += 1;
        while j < end && tokens[j].text != "," {
            if matches!(tokens[j].text, "(" | "[") {
                j = closing(tokens, j)?;
            }
            j += 1;
        }
        j += 1;
    }
    locals.locals.extend(found);
    Some(end)
}

impl Locals {
    /// The copy of `source` (the text this was parsed from) that writes out part `part`
    /// of local `index` (a vec4's second part is its w), or with `None`, a copy that
    /// captures nothing: it writes [`NOT_CAPTURED`] wherever the shader runs.
    pub fn variant(&self, source: &str, capture: Option<(usize, usize)>) -> String {
        let mut edits: Vec<(usize, usize, String)> = (self.mains.iter())
            .map(|&(s, e)| (s, e, RENAMED_MAIN.to_string()))
            .collect();
        let unset = format!("vec3({NOT_CAPTURED:e})");
        edits.push((
            self.global_at,
            self.global_at,
            format!("vec3 {CAPTURED} = {unset}; "),
        ));
        if let Some(local) = capture.and_then(|(i, part)| Some((self.locals.get(i)?, part))) {
            let (local, part) = local;
            if let Some(expression) = widened(local, part) {
                let write = format!("{CAPTURED} = {expression};");
                let end = self.block_ends.get(local.block).copied().unwrap_or(0);
                for &(s, e) in &self.exits {
                    if s >= local.declared_end && e <= end {
                        edits.push((s, s, format!("{{ {write} ")));
                        edits.push((e, e, " }".into()));
                    }
                }
                edits.push((end, end, format!("{write} ")));
            }
        }
        edits.sort_by_key(|&(s, e, _)| (s, e));
        let mut out = String::with_capacity(source.len() + 256);
        let mut at = 0;
        for (s, e, text) in edits {
            if s < at {
                continue;
            }
            out.push_str(&source[at..s]);
            out.push_str(&text);
            at = e;
        }
        out.push_str(&source[at..]);
        out.push_str(&format!(
            "\nvoid main()\n{{\n    {RENAMED_MAIN}();\n    {} = vec4({CAPTURED}, 1.0);\n}}\n",
            self.output
        ));
        out
    }
}

/// A local's part widened to the vec3 the copy writes.
fn widened(local: &Local, part: usize) -> Option<String> {
    let n = &local.name;
    Some(match (local.components?, part) {
        (1, 0) => format!("vec3(float({n}), 0.0, 0.0)"),
        (2, 0) => format!("vec3(vec2({n}), 0.0)"),
        (3, 0) => format!("vec3({n})"),
        (4, 0) => format!("vec3(vec4({n}).xyz)"),
        (4, 1) => format!("vec3(float({n}.w), 0.0, 0.0)"),
        _ => return None,
    })
}

#[cfg(test)]
mod tests;
