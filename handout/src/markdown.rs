//! The handout as Markdown (`handout.md`), the same content as the HTML, with the PNGs
//! beside it. Diffs are ```diff blocks, which renderers colour by line.

use std::fmt::Write as _;

use crate::diff::FileDiff;
use crate::layout::Edition;
use crate::model::{Handout, StepPage};
use crate::student::Line;

pub fn document(handout: &Handout) -> String {
    let mut md = String::new();
    let contents = match handout.edition {
        Edition::Teacher => {
            "Teacher's edition. For each step: the lab section it covers, the shader ball \
             rendered with it, the change to the fragment shader since the previous step (as \
             `diff -u` shows it), the change to the Rust setup where there is one, and the \
             uniforms the shader reads."
        }
        Edition::Student => {
            "Student's edition (the answers are in the teacher's). For each step: the lab \
             section it covers, what your render should look like, the exercise, the lab's \
             figures to reproduce, and the shader with the step's new lines left blank."
        }
    };
    let _ = writeln!(
        md,
        "# Shading Lab — course handout\n\n\
         Real-time shading in nine steps: Rust and OpenGL 3.3 core. {contents}\n\n\
         Made by `cargo run -p handout -- --edition {} --markdown` from the step crates' \
         files; images {}×{}{}. To see one change in a terminal: `cargo run -p handout -- \
         diff 4 5`.\n",
        handout.edition.flag(),
        handout.size.width,
        handout.size.height,
        if handout.renderer.is_empty() {
            String::new()
        } else {
            format!(", rendered headless by {}", handout.renderer)
        }
    );
    for page in &handout.pages {
        let source = &page.source;
        let _ = writeln!(
            md,
            "- [{}](#step-{}) — {}",
            source.title, source.number, source.summary
        );
    }
    // The window's keys, as the README and the panel list them.
    let keys = crate::keys::controls();
    let _ = write!(md, "\n{}", crate::keys::markdown_table(&keys));
    for note in &keys.notes {
        let _ = write!(md, "\n{note}\n");
    }
    for (index, page) in handout.pages.iter().enumerate() {
        md.push_str("\n---\n\n");
        match handout.edition {
            Edition::Teacher => step(&mut md, page),
            Edition::Student => {
                let previous = index
                    .checked_sub(1)
                    .map(|i| handout.pages[i].source.shader.as_str());
                student_step(&mut md, page, previous);
            }
        }
    }
    md
}

/// A step for the students: no diffs, table or mistakes; the shader with blanks.
fn student_step(md: &mut String, page: &StepPage, previous: Option<&str>) {
    let source = &page.source;
    let _ = writeln!(
        md,
        "<a id=\"step-{}\"></a>\n\n## {}\n\n`{}` — *{}*\n",
        source.number, source.title, source.name, source.summary
    );
    if let Some(image) = page.images.first() {
        let _ = writeln!(md, "![What your render should look like]({})\n", image.file);
    }
    let _ = writeln!(
        md,
        "**Exercise:** `cargo run -p {0} -- --exercise` opens `exercises/{0}.glsl` and checks \
         each save against the step's own shader.\n",
        source.name
    );
    if !page.figure_rows.is_empty() {
        let _ = writeln!(
            md,
            "### Figures to reproduce\n\n`cargo run -p {} -- --figure NAME`\n",
            source.name
        );
        for shot in page.figure_rows.iter().flatten() {
            let _ = writeln!(
                md,
                "![{}]({})\n\n**{}** (`--figure {}`): {}\n",
                shot.title, shot.image.file, shot.title, shot.name, shot.caption
            );
        }
    }
    let _ = writeln!(
        md,
        "### Your shader: `{}`, this step's new lines left blank\n\n```glsl",
        source.shader_name()
    );
    let start = crate::student::start_shader(previous);
    for line in crate::student::with_blanks(&start, &source.shader) {
        match line {
            Line::Shown(text) | Line::New(text) => md.push_str(&text),
            Line::Blank { indent, number } => {
                let _ = write!(md, "{indent}________________________________ ({number})");
            }
            Line::Skipped(count) => {
                let _ = write!(md, "// … {count} lines as in the previous shader …");
            }
        }
        md.push('\n');
    }
    md.push_str("```\n");
}

fn step(md: &mut String, page: &StepPage) {
    let source = &page.source;
    let _ = writeln!(
        md,
        "<a id=\"step-{}\"></a>\n\n## {}\n\n`{}` — *{}*\n",
        source.number, source.title, source.name, source.summary
    );
    for image in &page.images {
        let _ = writeln!(
            md,
            "![{}, {}]({})\n",
            source.name,
            image.caption.to_lowercase(),
            image.file
        );
    }
    if let Some(change) = &page.change {
        let _ = writeln!(md, "![{}]({})\n", change.caption, change.file);
    }
    if !page.figure_rows.is_empty() {
        let _ = writeln!(
            md,
            "### The lab's figures\n\n`cargo run -p {} -- --figure NAME`\n",
            source.name
        );
        for row in &page.figure_rows {
            let cells: Vec<String> = row
                .iter()
                .map(|shot| format!("![{}]({})", shot.title, shot.image.file))
                .collect();
            let captions: Vec<String> = row
                .iter()
                .map(|shot| format!("**{}** (`{}`): {}", shot.title, shot.name, shot.caption))
                .collect();
            let _ = writeln!(md, "{}\n\n{}\n", cells.join(" "), captions.join("<br>"));
        }
    }
    crate::pixel_table::markdown(md, page);
    match &page.diff {
        None => {
            let _ = writeln!(
                md,
                "### The fragment shader: `{}`\n\n```glsl\n{}```\n",
                source.shader_name(),
                with_final_newline(&source.shader)
            );
        }
        Some(diff) => {
            let previous = source.number - 1;
            diff_block(
                md,
                &format!("Fragment shader since step {previous}"),
                &diff.shader,
            );
            if diff.rust_setup_changes {
                diff_block(md, &format!("Rust setup since step {previous}"), &diff.rust);
            } else {
                let _ = writeln!(
                    md,
                    "Rust setup: unchanged (`{}` differs from step {previous}'s only in the \
                     doc line and the step's names).\n",
                    source.lib_rs_name()
                );
            }
        }
    }
    if !page.uniforms.is_empty() {
        md.push_str("### Uniforms the shader reads\n\n| uniform | type | |\n|---|---|---|\n");
        for uniform in &page.uniforms {
            let new = if uniform.new { "new" } else { "" };
            let _ = writeln!(
                md,
                "| `{}` | `{}` | {new} |",
                uniform.name, uniform.glsl_type
            );
        }
    }
}

fn diff_block(md: &mut String, heading: &str, diff: &FileDiff) {
    let (added, removed) = diff.counts();
    let _ = writeln!(md, "### {heading} (+{added} −{removed})\n");
    if diff.is_empty() {
        let _ = writeln!(
            md,
            "No change: `{}` and `{}` are the same.\n",
            diff.old_name, diff.new_name
        );
    } else {
        let _ = writeln!(md, "```diff\n{}```\n", with_final_newline(&diff.unified));
    }
}

fn with_final_newline(text: &str) -> String {
    if text.ends_with('\n') {
        text.to_string()
    } else {
        format!("{text}\n")
    }
}
