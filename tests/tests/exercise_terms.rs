//! Every input of a step's shader shows in some check view: for each uniform and sampler
//! the step's own shader reads, a variant of its source with that input replaced by a
//! constant (a texture lookup by white, the default texture of a material without a map)
//! fails some view. So a student who leaves out, say, the specular map fails the check.

use common::Options;
use lab_check::exercise::check::{self, Difference};
use lab_check::exercise::views;
use lab_render::headless::HeadlessContext;
use lab_render::shader::{build_program, read_source};
use lab_render::Lab;

/// The uniforms the fragment shader `source` declares, with their types.
fn declared(source: &str) -> Vec<(String, String)> {
    source
        .lines()
        .filter_map(|line| {
            let line = line.split("//").next()?.trim();
            let rest = line.strip_prefix("uniform ")?.strip_suffix(';')?;
            let (kind, name) = rest.split_once(' ')?;
            Some((kind.trim().to_string(), name.trim().to_string()))
        })
        .collect()
}

fn is_word(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// `source` with every use of uniform `name` (of GLSL type `kind`) replaced by a
/// constant; its declaration stays.
fn without(source: &str, kind: &str, name: &str) -> String {
    let declaration = format!("uniform {kind} {name};");
    let (head, body) = source.split_at(source.find(&declaration).unwrap() + declaration.len());
    let mut out = head.to_string();
    if kind.starts_with("sampler") {
        // texture(NAME, coordinates) → white, up to the call's closing parenthesis.
        let call = format!("texture({name},");
        let mut rest = body;
        while let Some(at) = rest.find(&call) {
            out += &rest[..at];
            let mut depth = 0;
            let end = rest[at..]
                .char_indices()
                .find_map(|(i, c)| {
                    depth += (c == '(') as i32 - (c == ')') as i32;
                    (c == ')' && depth == 0).then_some(at + i + 1)
                })
                .unwrap();
            out += "vec4(1.0)";
            rest = &rest[end..];
        }
        return out + rest;
    }
    let constant = match kind {
        "float" => "1.0",
        "vec3" => "vec3(0.5)",
        "mat3" => "mat3(1.0)",
        other => panic!("no constant for a {other} uniform ({name})"),
    };
    let mut rest = body;
    while let Some(at) = rest.find(name) {
        let before = rest[..at].chars().next_back().is_some_and(is_word);
        let after = rest[at + name.len()..].chars().next().is_some_and(is_word);
        out += &rest[..at];
        out += if before || after { name } else { constant };
        rest = &rest[at + name.len()..];
    }
    out + rest
}

#[test]
fn the_variant_is_the_shader_with_one_input_a_constant() {
    let source = "uniform vec3 a;\nuniform sampler2D t;\nvoid main() { vec3 ab = a * texture(t, f(x, y)).xyz + a; }";
    assert_eq!(
        without(source, "vec3", "a"),
        "uniform vec3 a;\nuniform sampler2D t;\nvoid main() { vec3 ab = vec3(0.5) * texture(t, f(x, y)).xyz + vec3(0.5); }"
    );
    assert_eq!(
        without(source, "sampler2D", "t"),
        "uniform vec3 a;\nuniform sampler2D t;\nvoid main() { vec3 ab = a * vec4(1.0).xyz + a; }"
    );
}

#[test]
fn every_uniform_and_sampler_the_answer_reads_shows_in_some_view() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let vertex = lab_render::shader::vertex_shader_path();
    let vertex_source = read_source(&vertex).unwrap();
    let mut unseen = Vec::new();
    for n in 1..=9 {
        let step = tests::step(n);
        let own = read_source(&step.fragment_shader).unwrap();
        let answer =
            build_program(gl, (&vertex, &vertex_source), (&step.fragment_shader, &own)).unwrap();
        let read: Vec<(String, String)> = declared(&own)
            .into_iter()
            .filter(|(_, name)| answer.is_active(name))
            .collect();
        assert!(!read.is_empty(), "step {n} reads no uniform");
        let options = Options::with_size(check::CHECK_SIZE[0], check::CHECK_SIZE[1]);
        let mut lab = Lab::new(gl, step.clone(), &options).unwrap();
        let list = views::list(&lab.step, &lab.defaults()).unwrap();
        let mut programs = vec![None];
        for (kind, name) in &read {
            let variant = without(&own, kind, name);
            assert_ne!(variant, own, "step {n}: {name} is not replaced");
            let program = build_program(
                gl,
                (&vertex, &vertex_source),
                (&step.fragment_shader, &variant),
            );
            programs.push(Some(program.unwrap_or_else(|e| panic!("{name}: {e:#}"))));
        }
        let frames = check::render(gl, &mut lab, &list, &mut programs).unwrap();
        for ((_, name), variant) in read.iter().zip(&frames[1..]) {
            let failing: Vec<String> = (list.iter().zip(&frames[0]).zip(variant))
                .filter_map(|((view, answer), frame)| {
                    let d = Difference::of(frame, answer);
                    (!d.passes()).then(|| format!("{} (max {})", view.name, d.max))
                })
                .collect();
            println!("step {n}: {name} a constant: fails {failing:?}");
            if failing.is_empty() {
                unseen.push(format!("step {n}: {name}"));
            }
        }
    }
    assert!(
        unseen.is_empty(),
        "a constant for these passes every view: {unseen:?}"
    );
}
