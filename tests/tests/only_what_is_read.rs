//! Only what the scene requires: a cube map or material texture is loaded when the linked
//! program samples it, each file once, and never for a material no face uses.

use std::fs;
use std::path::{Path, PathBuf};

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::model::Model;
use lab_render::reload::Reload;
use lab_render::texture::CUBE_FACES;
use lab_render::Lab;
use tests::{scratch_dir, step};

/// A folder of six files named as faces that are not images: decoding any of them fails.
fn undecodable_cube_map(dir: &Path) -> PathBuf {
    let folder = dir.join("broken_sky");
    fs::create_dir_all(&folder).unwrap();
    for face in CUBE_FACES {
        fs::write(folder.join(format!("{face}.jpg")), b"not a JPEG at all").unwrap();
    }
    folder
}

fn small_cube_map(dir: &Path) -> PathBuf {
    let folder = dir.join("small_sky");
    fs::create_dir_all(&folder).unwrap();
    for (index, face) in CUBE_FACES.iter().enumerate() {
        image::RgbImage::from_pixel(8, 8, image::Rgb([40 * index as u8, 90, 200]))
            .save(folder.join(format!("{face}.png")))
            .unwrap();
    }
    folder
}

fn options_with_envmap(folder: &Path) -> Options {
    Options {
        envmap: Some(folder.display().to_string()),
        ..Options::with_size(32, 32)
    }
}

#[test]
fn steps_that_do_not_sample_the_cube_map_never_decode_it() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let folder = undecodable_cube_map(&scratch_dir("lazy_envmap_steps"));
    let options = options_with_envmap(&folder);
    for number in 1..=7 {
        let lab = Lab::new(gl, step(number), &options)
            .unwrap_or_else(|e| panic!("step {number} decoded the cube map: {e:#}"));
        assert!(!lab.program.samples_cube_map(), "step {number}");
        assert!(!lab.environment.is_loaded(), "step {number}");
    }
    for number in 8..=9 {
        let error = Lab::new(gl, step(number), &options).err();
        let message = format!("{:#}", error.expect("steps 8 and 9 sample the cube map"));
        assert!(message.contains("posx.jpg"), "step {number}: {message}");
    }
}

#[test]
fn a_missing_cube_map_is_still_an_error_at_every_step() {
    let context = HeadlessContext::new().unwrap();
    let options = options_with_envmap(Path::new("/no/such/sky"));
    let error = Lab::new(&context.gl, step(1), &options).err().unwrap();
    assert!(format!("{error:#}").contains("/no/such/sky"), "{error:#}");
}

#[test]
fn switching_to_a_shader_that_samples_it_loads_it_then() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let dir = scratch_dir("lazy_envmap_switch");
    let options = options_with_envmap(&small_cube_map(&dir));
    let lab = Lab::new(gl, step(8), &options).unwrap();
    assert!(lab.environment.is_loaded());

    // Step 8's setup with step 7's shader: no cube map until step 8's shader is back.
    let options = Options {
        fragment_shader: Some(step(7).fragment_shader),
        ..options
    };
    let mut lab = Lab::new(gl, step(8), &options).unwrap();
    assert!(!lab.environment.is_loaded());
    let own = step(8).fragment_shader;
    assert!(matches!(
        lab.set_fragment_shader(gl, &own),
        Some(Reload::Loaded(_))
    ));
    assert!(lab.environment.is_loaded());
}

#[test]
fn a_cube_map_that_fails_to_load_keeps_the_last_good_shader() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let dir = scratch_dir("lazy_envmap_last_good");
    let options = options_with_envmap(&undecodable_cube_map(&dir));
    let mut lab = Lab::new(gl, step(7), &options).unwrap();
    let before = *lab.program.program;
    let outcome = lab.set_fragment_shader(gl, &step(8).fragment_shader);
    let Some(Reload::Failed(message)) = outcome else {
        panic!("switching to a shader that samples a broken cube map did not fail");
    };
    assert!(message.contains("posx.jpg"), "{message}");
    assert_eq!(
        *lab.program.program, before,
        "the last good program is not kept"
    );
    assert!(!lab.program.samples_cube_map());
    assert!(lab.messages.iter().any(|m| m.contains("last good")));
}

#[test]
fn choosing_a_cube_map_while_the_shader_does_not_sample_it_loads_nothing() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let dir = scratch_dir("lazy_envmap_choose");
    let mut lab = Lab::new(gl, step(5), &Options::with_size(32, 32)).unwrap();
    let broken = undecodable_cube_map(&dir);
    lab.set_environment(gl, &broken.display().to_string())
        .unwrap();
    assert!(!lab.environment.is_loaded());
    assert_eq!(lab.settings.environment, broken.display().to_string());
    // A folder that is not a cube map is refused at once, and the choice stays.
    let error = lab.set_environment(gl, "/no/such/sky").unwrap_err();
    assert!(format!("{error:#}").contains("/no/such/sky"));
    assert_eq!(lab.settings.environment, broken.display().to_string());
}

/// An MTL of `materials` materials that all name one texture, and a triangle using
/// `used` of them (the first ones).
fn atlas_model(dir: &Path, materials: usize, used: usize) -> PathBuf {
    image::RgbImage::from_fn(64, 64, |x, y| image::Rgb([x as u8 * 4, y as u8 * 4, 128]))
        .save(dir.join("atlas.png"))
        .unwrap();
    let mut mtl = String::new();
    for index in 0..materials {
        mtl += &format!("newmtl m{index}\nKd 1 1 1\nmap_Kd atlas.png\nmap_Ks ./atlas.png\n\n");
    }
    // A material no face uses, with a texture that does not exist: never read.
    mtl += "newmtl unused\nmap_Kd missing.png\n";
    fs::write(dir.join("atlas.mtl"), mtl).unwrap();
    let mut obj =
        String::from("mtllib atlas.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n");
    for index in 0..used {
        obj += &format!("usemtl m{index}\nf 1/1 2/2 3/3\n");
    }
    fs::write(dir.join("atlas.obj"), obj).unwrap();
    dir.join("atlas.obj")
}

#[test]
fn a_texture_shared_by_many_materials_is_loaded_once() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let dir = scratch_dir("shared_atlas");
    let model = Model::load(gl, &atlas_model(&dir, 300, 3)).unwrap();
    assert!(model.data.warnings.is_empty(), "{:?}", model.data.warnings);
    // One file, read as sRGB colour for both the diffuse and the specular map.
    assert_eq!(model.loaded_files(), 1);
    let first = model.textures_of(0)[0].1;
    for material in 0..3 {
        assert_eq!(
            model.textures_of(material)[0].1,
            first,
            "material {material}"
        );
        assert_eq!(
            model.textures_of(material)[1].1,
            first,
            "material {material}"
        );
    }
    // The 297 materials no face uses keep the default, and stay listed.
    assert_ne!(model.textures_of(3)[0].1, first);
    assert_eq!(model.materials().len(), 301);
}

#[test]
fn material_maps_load_when_a_shader_samples_them() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let dir = scratch_dir("lazy_maps");
    let path = atlas_model(&dir, 2, 2);
    // The specular map of every material is a file that does not decode.
    let mtl = fs::read_to_string(dir.join("atlas.mtl")).unwrap();
    fs::write(
        dir.join("atlas.mtl"),
        mtl.replace("map_Ks ./atlas.png", "map_Ks shiny.png"),
    )
    .unwrap();
    fs::write(dir.join("shiny.png"), b"not a PNG").unwrap();
    let options = Options {
        model: Some(path),
        ..Options::with_size(32, 32)
    };
    let mut lab = Lab::new(gl, step(1), &options).unwrap();
    let warned = |lab: &Lab| lab.messages.iter().any(|m| m.contains("shiny.png"));
    // Step 1 reads only the diffuse map: the bad specular file is not touched yet.
    assert!(!lab.program.is_active("specular_texture"));
    assert!(!warned(&lab), "{:?}", lab.messages);
    let loaded = lab.model.loaded_files();
    lab.set_fragment_shader(gl, &step(9).fragment_shader);
    assert!(lab.program.is_active("specular_texture"));
    assert!(warned(&lab), "{:?}", lab.messages);
    // One warning for the file, naming both materials' share of it.
    let warnings: Vec<_> = lab
        .messages
        .iter()
        .filter(|m| m.contains("shiny.png"))
        .collect();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("1 more"), "{}", warnings[0]);
    assert!(lab.model.loaded_files() >= loaded);
}

#[test]
fn a_new_model_reuses_the_textures_it_shares_with_the_last() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let first = atlas_model(&scratch_dir("reuse_a"), 2, 2);
    let options = Options {
        model: Some(first.clone()),
        ..Options::with_size(32, 32)
    };
    let mut lab = Lab::new(gl, step(1), &options).unwrap();
    let texture = lab.model.textures_of(0)[0].1;
    // The same files again, under another name: the same texture object.
    let second = first.with_file_name("again.obj");
    fs::copy(&first, &second).unwrap();
    lab.set_model(gl, &second).unwrap();
    assert_eq!(lab.model.textures_of(0)[0].1, texture);
    // Another model: the atlas is no longer held, only that model's own files.
    let ball = lab_scene::assets::default_model_path();
    lab.set_model(gl, &ball).unwrap();
    let alone = Lab::new(gl, step(1), &Options::with_size(32, 32)).unwrap();
    assert_eq!(lab.model.loaded_files(), alone.model.loaded_files());
}
