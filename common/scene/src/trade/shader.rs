//! The variants that change the fragment shader, as text added to the student's own
//! shader: `#define`s after its `#version` line (with a `#line` so that errors name the
//! file's own lines), a function before `main` where one replaces a call, and one
//! initializer replaced in place. The lab's GLSL names stay as they are, and so does
//! every line the student wrote that the variant does not name.

use super::{Selection, Trade};

/// The fragment shader `source` with the picks' changes, or `None` where no pick
/// changes the GLSL; an error says which line the variant needs and the shader lacks.
pub fn transform(selection: &Selection, source: &str) -> Result<Option<String>, String> {
    let mut prelude = String::new();
    let mut text = source.to_string();
    let mut before_main = String::new();
    let mut after = String::new();

    if selection.get(Trade::Encoding) == "pow" {
        // The lab's main runs as a function; a new main encodes what it wrote.
        prelude += "#define main tradeLabMain\n";
        after += "\n#undef main\nvoid main()\n{\n    tradeLabMain();\n    \
                fragmentColor.rgb = pow(max(fragmentColor.rgb, vec3(0.0)), vec3(1.0 / 2.2));\n}\n";
    }
    match selection.get(Trade::Normalization) {
        "none" => text = replace_initializer(&text, NORMALIZATION, "1.0")?,
        "exact" => {
            let exact = "(material_specular_exponent + 2.0) * (material_specular_exponent + 4.0) \
                / (8.0 * (exp2(-material_specular_exponent / 2.0) + material_specular_exponent))";
            text = replace_initializer(&text, NORMALIZATION, exact)?;
        }
        _ => {}
    }
    match selection.get(Trade::Fresnel) {
        "schlick-ior" => before_main += FRESNEL_SCHLICK_IOR,
        "equations" => before_main += FRESNEL_EQUATIONS,
        _ => {}
    }
    if prelude.is_empty() && before_main.is_empty() && text == source {
        return Ok(None);
    }
    if !before_main.is_empty() {
        text = insert_before_main(&text, &before_main)?;
    }
    Ok(Some(add_prelude(&text, &prelude) + &after))
}

const NORMALIZATION: &str = "specularNormalizationFactor";

// The index replaces the specular colour (r0) the call passes; the specular map, which
// the colour was multiplied by, still scales the result where it is a texture.
const FRESNEL_SCHLICK_IOR: &str = "\
// Trade fresnel=schlick-ior: r0 from the index of refraction n = 1.5.
vec3 tradeFresnel(vec3 r0, float cosAngle)
{
    float n = 1.5;
    float r = (n - 1.0) / (n + 1.0);
    vec3 map = texture(specular_texture, v2f_texCoord).xyz;
    return map * (r * r + (1.0 - r * r) * pow(max(0.0, 1.0 - cosAngle), 5.0));
}
#define fresnelSchlick tradeFresnel
";

const FRESNEL_EQUATIONS: &str = "\
// Trade fresnel=equations: unpolarised Fresnel reflectance of a dielectric, n = 1.5.
vec3 tradeFresnel(vec3 r0, float cosAngle)
{
    float n = 1.5;
    float c = clamp(cosAngle, 0.0, 1.0);
    float sinT2 = (1.0 - c * c) / (n * n);
    float cosT = sqrt(max(0.0, 1.0 - sinT2));
    float rs = (c - n * cosT) / (c + n * cosT);
    float rp = (n * c - cosT) / (n * c + cosT);
    vec3 map = texture(specular_texture, v2f_texCoord).xyz;
    return map * (0.5 * (rs * rs + rp * rp));
}
#define fresnelSchlick tradeFresnel
";

/// The line number (1-based) of the `#version` line, if the text has one.
fn version_line(text: &str) -> Option<usize> {
    (text.lines()).position(|l| l.trim_start().starts_with("#version"))
}

/// `prelude` after the `#version` line, then a `#line` that gives the next line its
/// number in the file.
fn add_prelude(text: &str, prelude: &str) -> String {
    if prelude.is_empty() {
        return text.to_string();
    }
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let at = version_line(text).map_or(0, |i| i + 1);
    let mut out: String = lines[..at].concat();
    if !out.is_empty() && !out.ends_with('\n') {
        out.push('\n');
    }
    out += prelude;
    out += &format!("#line {}\n", at + 1);
    out += &lines[at..].concat();
    out
}

/// `insert` before the line that declares `void main`, then a `#line` back.
fn insert_before_main(text: &str, insert: &str) -> Result<String, String> {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let at = lines
        .iter()
        .position(|l| {
            let words: Vec<&str> = l
                .split(|c: char| !c.is_alphanumeric() && c != '_')
                .collect();
            words.windows(2).any(|w| w == ["void", "main"])
                || l.trim_start().starts_with("void main")
        })
        .ok_or("this trade adds a function before `void main()`, and the shader has none")?;
    Ok(format!(
        "{}{insert}#line {}\n{}",
        lines[..at].concat(),
        at + 1,
        lines[at..].concat()
    ))
}

/// Replaces the initializer of `float NAME = …;` with `value`, on the same line so
/// that the file's line numbers stay.
fn replace_initializer(text: &str, name: &str, value: &str) -> Result<String, String> {
    let pattern = format!("float {name}");
    let start = text.find(&pattern).ok_or_else(|| {
        format!(
            "this trade changes the line `float {name} = …;` of the step's shader, and \
             the shader has no such declaration: keep that name to use it"
        )
    })?;
    let rest = &text[start + pattern.len()..];
    let equals = rest.trim_start();
    if !equals.starts_with('=') {
        return Err(format!(
            "this trade changes the value of `float {name} = …;`, and the shader declares \
             {name} without one"
        ));
    }
    let value_start = start + pattern.len() + (rest.len() - equals.len()) + 1;
    let end = text[value_start..]
        .find(';')
        .map(|i| value_start + i)
        .ok_or_else(|| format!("`float {name} = …` has no `;` after it"))?;
    // The removed text's line breaks stay, so the lines after keep their numbers.
    let breaks = "\n".repeat(text[value_start..end].matches('\n').count());
    Ok(format!(
        "{} {value}{breaks}{}",
        &text[..value_start],
        &text[end..]
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHADER: &str = "#version 330\nout vec4 fragmentColor;\nuniform float \
        material_specular_exponent;\nvoid main()\n{\n    float specularNormalizationFactor \
        =\n        (material_specular_exponent + 2.0) / 2.0;\n    fragmentColor = \
        vec4(specularNormalizationFactor);\n}\n";

    fn pick(trade: Trade, variant: &'static str) -> Selection {
        let mut selection = Selection::default();
        selection.set(trade, variant);
        selection
    }

    #[test]
    fn the_labs_variants_leave_the_shader_alone() {
        assert_eq!(transform(&Selection::default(), SHADER), Ok(None));
    }

    #[test]
    fn pow_wraps_main_and_keeps_the_line_numbers() {
        let text = transform(&pick(Trade::Encoding, "pow"), SHADER)
            .unwrap()
            .unwrap();
        assert!(text.starts_with("#version 330\n#define main tradeLabMain\n#line 2\nout vec4"));
        assert!(text.contains("tradeLabMain();"));
    }

    #[test]
    fn normalization_changes_only_the_initializer() {
        let text = transform(&pick(Trade::Normalization, "none"), SHADER)
            .unwrap()
            .unwrap();
        assert!(text.contains("float specularNormalizationFactor = 1.0\n;"));
        assert_eq!(text.lines().count(), SHADER.lines().count());
        let renamed = SHADER.replace("float specularNormalizationFactor", "float k");
        let error = transform(&pick(Trade::Normalization, "none"), &renamed).unwrap_err();
        assert!(
            error.contains("float specularNormalizationFactor = …;"),
            "{error}"
        );
    }
}
