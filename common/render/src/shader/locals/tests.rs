//! The finding of locals and the copies, on a small shader with the awkward cases.

use super::*;

const SHADER: &str = "#version 330\n\
    out vec4 fragmentColor; // the colour\n\
    uniform vec3 c;\n\
    float helper(float x, out float y) { float t = x; y = t; return t; }\n\
    void main()\n\
    {\n\
        /* vec3 commented = vec3(1); */\n\
        vec3 a = c * 2.0, b;\n\
        float later;\n\
        b = a;\n\
        if (a.x > 0.0) { float inBranch = 1.0; later = inBranch; } else later = 2.0;\n\
        mat3 m = mat3(1.0);\n\
        for (int i = 0; i < 3; i++) { later += 1.0; }\n\
        if (later > 9.0) return;\n\
        vec4 all = vec4(a, later);\n\
        fragmentColor = all;\n\
    }\n";

#[test]
fn finds_mains_locals_in_order_with_their_lines() {
    let locals = parse(SHADER).unwrap();
    let names: Vec<(&str, u32)> = (locals.locals.iter())
        .map(|l| (l.name.as_str(), l.line))
        .collect();
    assert_eq!(
        names,
        [
            ("a", 8),
            ("b", 8),
            ("later", 9),
            ("inBranch", 11),
            ("m", 12),
            ("all", 15)
        ]
    );
    assert_eq!(locals.output, "fragmentColor");
    assert!(locals.locals[4]
        .unwritable
        .as_deref()
        .unwrap()
        .contains("matrix"));
    assert_eq!(locals.locals[5].parts(), 2);
}

#[test]
fn a_copy_captures_at_the_blocks_end_and_before_each_exit() {
    let locals = parse(SHADER).unwrap();
    let copy = locals.variant(SHADER, Some((2, 0)));
    assert_eq!(copy.lines().count(), SHADER.lines().count() + 6, "{copy}");
    assert!(
        copy.contains(
            "if (later > 9.0) { shadingLabCaptured_ = vec3(float(later), 0.0, 0.0); return; }"
        ),
        "{copy}"
    );
    assert!(
        copy.contains("shadingLabCaptured_ = vec3(float(later), 0.0, 0.0); }\n\nvoid main()"),
        "{copy}"
    );
    assert!(copy.contains("void shadingLabStudentMain_()"), "{copy}");
    // The branch's variable: at its own block's end.
    let copy = locals.variant(SHADER, Some((3, 0)));
    assert!(
        copy.contains("later = inBranch; shadingLabCaptured_ = vec3(float(inBranch), 0.0, 0.0); }"),
        "{copy}"
    );
}

#[test]
fn a_shader_without_main_or_output_says_so() {
    assert!(parse("void f() {}").unwrap_err().contains("main"));
    assert!(parse("void main() { }").unwrap_err().contains("out vec4"));
}
