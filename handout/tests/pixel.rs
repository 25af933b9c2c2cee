//! The handout's "One pixel, term by term": every step's page marks a pixel of its
//! default view and lists exactly the local variables of the step's `main`, in the
//! shader's order, with the numbers `--probe` gives for that pixel.

use std::path::PathBuf;
use std::sync::OnceLock;

use common::Options;
use handout::{Config, Handout};
use tests::scratch_dir;

/// A handout at the default size, made once for the tests that read it.
fn handout() -> &'static (PathBuf, Handout) {
    static HANDOUT: OnceLock<(PathBuf, Handout)> = OnceLock::new();
    HANDOUT.get_or_init(|| {
        let dir = scratch_dir("handout-pixel");
        let config = Config {
            markdown: true,
            ..Config::new(&dir)
        };
        let handout = handout::generate(&all_steps::all_steps(), &config).expect("generate");
        (dir, handout)
    })
}

/// The local variables `main` declares, in order, read from the shader's own text.
fn declared_in_main(shader: &str) -> Vec<String> {
    let body = &shader[shader.find("void main()").expect("a main")..];
    let types = ["float ", "vec2 ", "vec3 ", "vec4 "];
    (body.lines().map(str::trim))
        .filter(|line| !line.starts_with("//"))
        .filter_map(|line| types.iter().find_map(|t| line.strip_prefix(t)))
        .map(|rest| {
            let end = rest
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            rest[..end].to_string()
        })
        .collect()
}

/// The names in the `class="term"` rows of a page's section.
fn html_terms(section: &str) -> Vec<String> {
    (section.split("<tr class=\"term\"><td><code>").skip(1))
        .map(|rest| rest[..rest.find("</code>").unwrap()].to_string())
        .collect()
}

#[test]
fn each_page_lists_exactly_its_shaders_terms_at_the_marked_pixel() {
    let (dir, handout) = handout();
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let markdown = std::fs::read_to_string(dir.join("handout.md")).unwrap();
    assert_eq!(handout.pages.len(), 9);
    for page in &handout.pages {
        let name = &page.source.name;
        let declared = declared_in_main(&page.source.shader);
        assert!(!declared.is_empty(), "{name}: no locals read");
        let pixel = page
            .pixel
            .as_ref()
            .unwrap_or_else(|| panic!("{name}: no pixel"));
        let terms: Vec<String> = pixel.terms().map(|r| r.name.clone()).collect();
        assert_eq!(terms, declared, "{name}: the table's terms");
        // A swatch beside each colour, and only there.
        let colours = [
            "materialDiffuse",
            "incomingLight",
            "materialSpecular",
            "fresnelSpecular",
            "envSample",
            "fresnelSpecularEye",
            "outgoingLight",
            "fragmentColor",
        ];
        for row in &pixel.rows {
            let colour = colours.contains(&row.name.as_str());
            assert_eq!(
                row.swatch.is_some(),
                colour,
                "{name}: {}'s swatch",
                row.name
            );
        }

        // The step's sheet: the ring at the pixel on the default view; the pixel's
        // block: the heading, the rule and the same terms.
        let sheet_start = html
            .find(&format!("<section class=\"step\" id=\"{name}\">"))
            .unwrap_or_else(|| panic!("{name}: no sheet"));
        let sheet = &html[sheet_start..];
        let sheet = &sheet[..sheet.find("</section>").unwrap()];
        let ring = format!(
            "cx=\"{}\" cy=\"{}\"",
            pixel.x as f64 + 0.5,
            pixel.y as f64 + 0.5
        );
        assert!(sheet.contains(&ring), "{name}: no ring at the pixel");
        let start = sheet
            .find(&format!("id=\"{name}-pixel\""))
            .unwrap_or_else(|| panic!("{name}: no section"));
        let section = &sheet[start..];
        let section = &section[..section.find("</div></div>").unwrap()];
        assert!(section.contains("One pixel, term by term"), "{name}");
        assert!(section.contains("brightens most") || section.contains("brightest"));
        // Each swatch is labelled with its colour's codes, for a grey print.
        for row in pixel
            .rows
            .iter()
            .filter(|r| r.name != "pixel" && r.name != "material")
        {
            if let Some(code) = row.swatch {
                let label = handout::pixel_table::codes(code).replace(' ', "&nbsp;");
                assert!(
                    section.contains(&label),
                    "{name}: {} has no `{label}`",
                    row.name
                );
            }
        }
        assert_eq!(html_terms(section), declared, "{name}: the page's rows");
        assert!(markdown.contains(&format!(
            "Pixel ({}, {}) of the default view",
            pixel.x, pixel.y
        )));
    }
}

#[test]
fn the_marked_pixel_is_what_probe_prints_there_and_shows_the_section() {
    let (dir, handout) = handout();
    let context = lab_render::headless::HeadlessContext::new().unwrap();
    for (page, step) in handout.pages.iter().zip(all_steps::all_steps()) {
        let name = &page.source.name;
        let pixel = page.pixel.as_ref().unwrap();
        let image = &page.images[0];
        // The page's command: `--probe X,Y --size WxH` on the default view.
        let options = Options::with_size(image.width, image.height);
        let mut lab = lab_render::Lab::new(&context.gl, step, &options).unwrap();
        let probe = lab_check::probe::probe(&context.gl, &mut lab, [pixel.x, pixel.y]).unwrap();
        let printed = probe.to_string();
        for row in &pixel.rows {
            let line = format!("{} = {}", row.name, row.value);
            assert!(printed.contains(&line), "{name}: {line} not in\n{printed}");
        }
        let png = image::open(dir.join(&image.file)).unwrap().to_rgb8();
        assert_eq!(png.get_pixel(pixel.x, pixel.y).0, pixel.screen, "{name}");
        assert_eq!(probe.screen, pixel.screen, "{name}");

        let value = |term: &str| {
            let row = pixel.rows.iter().find(|r| r.name == term);
            row.map(|r| r.value.clone()).unwrap_or_default()
        };
        let number = page.source.number;
        let scalar = |term: &str| value(term).parse::<f64>().unwrap();
        let vector = |term: &str| -> Vec<f64> {
            (value(term)
                .trim_matches(|c| c == '(' || c == ')')
                .split(", "))
            .map(|v| v.parse().unwrap())
            .collect()
        };
        // The section's own term carries the pixel: lit at 2, 3 and 5 to 7, on the
        // highlight for 5 to 7; the ambient light is most of it at 4, the reflection at
        // 8; the glowing inner sphere at 9.
        if [2, 3, 5, 6, 7].contains(&number) {
            assert!(scalar("incomingIntensity") > 0.0, "{name}: unlit");
        }
        if number == 4 {
            let (lit, all) = (vector("incomingLight"), vector("outgoingLight"));
            let diffuse = vector("materialDiffuse");
            let direct: f64 = (0..3).map(|c| lit[c] * diffuse[c]).sum();
            let all: f64 = all.iter().sum();
            assert!(
                all > 0.0 && direct < 0.5 * all,
                "{name}: {direct} of {all} is direct"
            );
        }
        if number == 8 {
            let (env, f) = (vector("envSample"), vector("fresnelSpecularEye"));
            let mirror: f64 = (0..3).map(|c| env[c] * f[c]).sum();
            let all: f64 = vector("outgoingLight").iter().sum();
            assert!(
                mirror > 0.5 * all,
                "{name}: the mirror term is {mirror} of {all}"
            );
        }
        if (5..=7).contains(&number) {
            assert!(scalar("cosHalfNormal") > 0.9, "{name}: off the highlight");
        }
        if number == 9 {
            assert_eq!(value("material"), "inner_sphere", "{name}");
        }
    }
}
