//! The README's table of the window's mouse and keys is the list the window, `--help` and
//! the panel use (`lab_scene::cli::CONTROLS`), as the handout renders it: a key changed
//! there fails here until the README is given the new table.

use std::path::Path;

/// The comment above the table, which names the command that prints it.
const MARKER: &str = "<!-- This table is `cargo run -p handout -- keys`";

#[test]
fn the_readme_key_table_is_the_one_the_window_lists() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md");
    let readme = std::fs::read_to_string(&path).expect("README.md is read");
    let want = handout::keys::markdown_table(&handout::keys::controls());
    let at = readme.find(MARKER).unwrap_or_else(|| {
        panic!(
            "README.md has no line starting {MARKER:?} above its table of keys: put it back, \
             with the table `cargo run -p handout -- keys` prints below it"
        )
    });
    let table: String = (readme[at..].lines().skip(1))
        .take_while(|line| line.starts_with('|'))
        .map(|line| format!("{line}\n"))
        .collect();
    assert!(
        table == want,
        "README.md's table of keys is not the window's list (common/src/cli.rs, CONTROLS).\n\
         Replace the table under {MARKER:?} with what `cargo run -p handout -- keys` prints:\n\
         {want}\nThe README has:\n{table}"
    );
}
