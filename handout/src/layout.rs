//! How the printed handout is cut into pages, decided when the page is written.
//!
//! Every part of a step's page is a [`Block`] whose height is computed here, from its
//! text and the fixed sizes in the style sheet (fonts in points, images in
//! millimetres), with widths taken from the widest common sans font, so the estimate is
//! at least what the browser lays out. [`paginate`] puts the blocks of one step on the
//! front page while they fit, starts the back page with a page break, and leaves out
//! (naming them) the blocks that would make a third page. The project's print test
//! checks the estimate against Chromium's pages.

use clap::ValueEnum;

/// The paper the handout is laid out for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum Paper {
    #[default]
    A4,
    Letter,
}

impl Paper {
    /// Width and height in millimetres.
    pub fn size_mm(self) -> (f64, f64) {
        match self {
            Paper::A4 => (210.0, 297.0),
            Paper::Letter => (215.9, 279.4),
        }
    }

    /// The CSS `@page` size.
    pub fn css(self) -> &'static str {
        match self {
            Paper::A4 => "A4",
            Paper::Letter => "letter",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Paper::A4 => "A4",
            Paper::Letter => "US Letter",
        }
    }

    /// The height a page's content may take, in millimetres: the page less its margins
    /// and a reserve for what the estimate cannot see (rounding, font metrics).
    pub fn content_height(self) -> f64 {
        self.size_mm().1 - 2.0 * MARGIN_MM - RESERVE_MM
    }
}

/// Which handout: the one for the students (questions, blanks) or the teacher's (answers).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum Edition {
    Student,
    #[default]
    Teacher,
}

impl Edition {
    pub fn name(self) -> &'static str {
        match self {
            Edition::Student => "student's edition",
            Edition::Teacher => "teacher's edition",
        }
    }

    pub fn flag(self) -> &'static str {
        match self {
            Edition::Student => "student",
            Edition::Teacher => "teacher",
        }
    }
}

/// The page margin on every side.
pub const MARGIN_MM: f64 = 8.0;
/// Kept free at the foot of every page.
pub const RESERVE_MM: f64 = 4.0;
/// The width of the content on both papers (A4 is the narrower).
pub const CONTENT_WIDTH_MM: f64 = 186.0;
/// The space after every block.
pub const BLOCK_GAP_MM: f64 = 1.5;

/// Millimetres per point.
pub const MM_PER_PT: f64 = 25.4 / 72.0;

/// A font size with the line height the style sheet gives it, both in points.
#[derive(Clone, Copy, Debug)]
pub struct Font {
    pub size_pt: f64,
    pub line_pt: f64,
    pub mono: bool,
}

pub const TEXT: Font = Font {
    size_pt: 8.5,
    line_pt: 11.0,
    mono: false,
};
pub const NOTE: Font = Font {
    size_pt: 8.0,
    line_pt: 10.0,
    mono: false,
};
pub const CAPTION: Font = Font {
    size_pt: 6.5,
    line_pt: 8.0,
    mono: false,
};
pub const CODE: Font = Font {
    size_pt: 6.5,
    line_pt: 7.5,
    mono: true,
};
/// `h3`: a line of 10pt bold with 1 mm below.
pub const H3_MM: f64 = 12.0 * MM_PER_PT + 1.0;

impl Font {
    pub fn line_mm(self) -> f64 {
        self.line_pt * MM_PER_PT
    }

    /// The lines `text` takes at this width, wrapped at spaces (and inside a word too
    /// long for a line, as `overflow-wrap: anywhere` does). At least one.
    pub fn lines(self, text: &str, width_mm: f64) -> usize {
        let em_mm = self.size_pt * MM_PER_PT;
        let width = |c: char| {
            if self.mono {
                MONO_EM
            } else {
                sans_em(c)
            }
        };
        let mut lines = 1;
        let mut used = 0.0;
        for word in text.split(' ') {
            let word_mm: f64 = word.chars().map(width).sum::<f64>() * em_mm;
            let space_mm = if used > 0.0 { width(' ') * em_mm } else { 0.0 };
            if used > 0.0 && used + space_mm + word_mm > width_mm {
                lines += 1;
                used = 0.0;
            } else {
                used += space_mm;
            }
            if word_mm > width_mm {
                // Broken anywhere: whole lines of it, and the rest starts the next.
                let full = (word_mm / width_mm).floor();
                lines += full as usize;
                used += word_mm - full * width_mm;
            } else {
                used += word_mm;
            }
        }
        lines
    }

    /// The height of `text` in millimetres at this width.
    pub fn height(self, text: &str, width_mm: f64) -> f64 {
        self.lines(text, width_mm) as f64 * self.line_mm()
    }

    /// The height of a `pre-wrap` listing: each line wrapped on its own.
    pub fn code_height(self, lines: &[&str], width_mm: f64) -> f64 {
        let count: usize = lines.iter().map(|l| self.lines(l, width_mm)).sum();
        count as f64 * self.line_mm()
    }
}

/// DejaVu Sans Mono's advance (Liberation Mono's is 0.600), with a little to spare.
const MONO_EM: f64 = 0.61;

/// A character's advance in DejaVu Sans, among the widest of the sans fonts a browser
/// falls back to, rounded up, in em; a bold run is up to a tenth wider, which the
/// rounding covers.
fn sans_em(c: char) -> f64 {
    let em = match c {
        ' ' | 'i' | 'j' | 'l' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' => 0.34,
        'f' | 't' | 'r' | '(' | ')' | '[' | ']' | '-' | '/' | '`' => 0.42,
        'm' | 'M' | 'W' | '—' | '…' => 1.0,
        'w' => 0.82,
        '=' | '+' | '<' | '>' | '×' | '−' | '≥' | '→' => 0.84,
        c if c.is_ascii_uppercase() => 0.76,
        c if c.is_ascii_digit() => 0.64,
        c if c.is_ascii_lowercase() => 0.64,
        _ => 0.7,
    };
    em * 1.05
}

/// A part of a page that is never split across pages, with its estimated height.
#[derive(Clone, Debug)]
pub struct Block {
    pub html: String,
    /// Millimetres, the gap after it included.
    pub height: f64,
    /// What it is, for the note that says it was left out, e.g. "the fragment
    /// shader's diff, hunk 2 of 3".
    pub what: String,
}

impl Block {
    pub fn new(html: String, content_height: f64, what: impl Into<String>) -> Block {
        Block {
            html,
            height: content_height + BLOCK_GAP_MM,
            what: what.into(),
        }
    }
}

/// Where one step's blocks went.
#[derive(Clone, Debug, Default)]
pub struct Pages {
    /// The blocks of the front page.
    pub front: Vec<Block>,
    /// The blocks of the back page, which starts with a page break; empty when the
    /// step fits one page.
    pub back: Vec<Block>,
    /// What did not fit on the sheet, in page order.
    pub left_out: Vec<String>,
}

/// Lays out one step's blocks on at most two pages of `height` millimetres each.
/// `continued` is the block that starts the back page (its running head); `notice`
/// makes the block that names what was left out, if anything was, which goes last.
pub fn paginate(
    blocks: Vec<Block>,
    height: f64,
    continued: &Block,
    notice: impl Fn(&[String]) -> Block,
) -> Pages {
    let mut reserve = 0.0;
    loop {
        let mut pages = place(&blocks, height, height - continued.height - reserve);
        if pages.left_out.is_empty() {
            if !pages.back.is_empty() {
                pages.back.insert(0, continued.clone());
            }
            return pages;
        }
        let note = notice(&pages.left_out);
        if note.height <= reserve {
            if pages.back.is_empty() && front_height(&pages) + note.height <= height {
                pages.front.push(note);
            } else {
                pages.back.insert(0, continued.clone());
                pages.back.push(note);
            }
            return pages;
        }
        // Make room for the note and try again; each round reserves more, so it ends.
        reserve = note.height;
    }
}

fn front_height(pages: &Pages) -> f64 {
    pages.front.iter().map(|b| b.height).sum()
}

fn place(blocks: &[Block], front: f64, back: f64) -> Pages {
    let mut pages = Pages::default();
    let mut on_back = false;
    let (mut used_front, mut used_back) = (0.0, 0.0);
    for block in blocks {
        if !on_back && used_front + block.height <= front {
            used_front += block.height;
            pages.front.push(block.clone());
            continue;
        }
        on_back = true;
        // Once one block is left out, so is the rest: a page that skips a part and
        // goes on would read as if nothing were missing.
        if pages.left_out.is_empty() && used_back + block.height <= back {
            used_back += block.height;
            pages.back.push(block.clone());
        } else {
            pages.left_out.push(block.what.clone());
        }
    }
    pages
}

#[cfg(test)]
mod unit_tests {
    use super::*;

    fn block(height: f64, what: &str) -> Block {
        Block {
            html: what.to_string(),
            height,
            what: what.to_string(),
        }
    }

    #[test]
    fn words_wrap_at_the_width() {
        // 10 characters of 0.61 em at 10 pt ≈ 21.5 mm.
        let font = Font {
            size_pt: 10.0,
            line_pt: 12.0,
            mono: true,
        };
        assert_eq!(font.lines("", 50.0), 1);
        assert_eq!(font.lines("aaaaaaaaaa", 22.0), 1);
        assert_eq!(font.lines("aaaaaaaaaa aaaaaaaaaa", 30.0), 2);
        assert_eq!(font.lines(&"a".repeat(100), 21.6), 10);
    }

    #[test]
    fn a_step_fills_the_front_then_the_back_then_says_what_is_left_out() {
        let continued = block(5.0, "continued");
        let notice = |left: &[String]| block(10.0, &format!("left out: {}", left.join(", ")));
        let one = paginate(
            vec![block(40.0, "a"), block(50.0, "b")],
            100.0,
            &continued,
            notice,
        );
        assert_eq!((one.front.len(), one.back.len()), (2, 0));

        let blocks = vec![block(60.0, "a"), block(50.0, "b"), block(40.0, "c")];
        let two = paginate(blocks, 100.0, &continued, notice);
        let back: Vec<&str> = two.back.iter().map(|b| b.what.as_str()).collect();
        assert_eq!(back, ["continued", "b", "c"]);

        let blocks = vec![block(90.0, "a"), block(60.0, "b"), block(40.0, "c")];
        let over = paginate(blocks, 100.0, &continued, notice);
        let back: Vec<&str> = over.back.iter().map(|b| b.what.as_str()).collect();
        assert_eq!(back, ["continued", "b", "left out: c"]);
        assert_eq!(over.left_out, ["c"]);
        let back_height: f64 = over.back.iter().map(|b| b.height).sum();
        assert!(back_height <= 100.0, "{back_height}");

        let too_tall = paginate(vec![block(250.0, "huge")], 100.0, &continued, notice);
        assert_eq!(too_tall.left_out, ["huge"]);
        assert_eq!(
            too_tall.front.len() + too_tall.back.len(),
            1,
            "only the note"
        );
    }
}
