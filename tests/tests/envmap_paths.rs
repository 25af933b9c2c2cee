//! Cube map folders: a path is resolved from where it was written, a bare bundled
//! name is used only when no such folder exists, and a face that is not there says
//! what is there instead.

use std::fs;
use std::path::Path;

use lab_render::headless::HeadlessContext;
use lab_render::texture::{self, CUBE_FACES};
use lab_scene::assets::{assets_dir, environment_folder};
use tests::scratch_dir;

fn faces(dir: &Path, extension: &str) {
    fs::create_dir_all(dir).unwrap();
    for face in CUBE_FACES {
        image::RgbImage::new(4, 4)
            .save(dir.join(format!("{face}.png")))
            .unwrap();
        if extension != "png" {
            let from = dir.join(format!("{face}.png"));
            fs::rename(&from, dir.join(format!("{face}.{extension}"))).unwrap();
        }
    }
}

#[test]
fn a_path_is_a_path_and_a_bare_name_is_bundled_only_when_nothing_else_has_it() {
    let bundled = assets_dir().join("envmaps");
    assert_eq!(environment_folder("Sky"), bundled.join("Sky"));
    assert_eq!(environment_folder("None"), bundled.join("None"));
    // Not bare: as written, never inside the bundled folder.
    assert_eq!(environment_folder("./Sky"), Path::new("./Sky"));
    assert_eq!(environment_folder("../models"), Path::new("../models"));
    // A folder of the user's named like a bundled one is the user's.
    let dir = scratch_dir("envmap_paths");
    let mine = dir.join("Debug");
    faces(&mine, "png");
    assert_eq!(environment_folder(&mine.display().to_string()), mine);
}

#[test]
fn a_face_that_is_not_there_says_what_is_there_instead() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("envmap_faces");
    let upper = dir.join("upper");
    faces(&upper, "PNG");
    for face in CUBE_FACES {
        let from = upper.join(format!("{face}.PNG"));
        fs::rename(&from, upper.join(format!("{}.PNG", face.to_uppercase()))).unwrap();
    }
    texture::load_cube_map(&context.gl, &upper).expect("POSX.PNG is posx.png");

    let odd = dir.join("odd");
    faces(&odd, "png");
    let error = |dir: &Path| {
        format!(
            "{:#}",
            texture::load_cube_map(&context.gl, dir).unwrap_err()
        )
    };
    fs::remove_file(odd.join("posx.png")).unwrap();
    fs::create_dir_all(odd.join("posx.png")).unwrap();
    let said = error(&odd);
    assert!(said.contains("posx.png is a folder"), "{said}");
    fs::remove_dir(odd.join("posx.png")).unwrap();
    std::os::unix::fs::symlink("posx.png", odd.join("posx.png")).unwrap();
    let said = error(&odd);
    assert!(said.contains("posx.png is a link that loops"), "{said}");
    fs::remove_file(odd.join("posx.png")).unwrap();
    fs::write(odd.join("posx.webp"), b"RIFF....WEBP").unwrap();
    let said = error(&odd);
    assert!(
        said.contains("posx.webp") && said.contains("convert it"),
        "{said}"
    );
    fs::remove_file(odd.join("posx.webp")).unwrap();
    let said = error(&odd);
    assert!(
        said.contains("face missing") && said.contains("posx.png"),
        "{said}"
    );

    let said = error(&environment_folder("sky"));
    assert!(
        said.contains("Debug, None, Sky") && said.contains("did you mean `Sky`"),
        "{said}"
    );
}

#[test]
fn a_saved_file_holds_whole_paths_that_load_back_from_anywhere() {
    let dir = scratch_dir("envmap_saved");
    let sky = dir.join("mysky");
    faces(&sky, "png");
    let relative = sky
        .strip_prefix(std::env::current_dir().unwrap())
        .map(Path::to_path_buf)
        .unwrap_or(sky.clone());
    let mut settings = lab_scene::settings::Settings::for_model(
        common::glam::Vec3::ZERO,
        common::glam::Vec3::ONE,
        &[],
    );
    settings.environment = relative.display().to_string();
    let saved = dir.join("saved").join("view.toml");
    fs::create_dir_all(saved.parent().unwrap()).unwrap();
    lab_scene::settings_file::save(&settings, &saved).unwrap();
    let table = lab_scene::settings_file::read(&saved).unwrap();
    let environment = table["environment"].as_str().unwrap();
    assert_eq!(
        Path::new(environment).canonicalize().unwrap(),
        sky.canonicalize().unwrap()
    );
    settings.environment = "Sky".into();
    lab_scene::settings_file::save(&settings, &saved).unwrap();
    let table = lab_scene::settings_file::read(&saved).unwrap();
    assert_eq!(table["environment"].as_str(), Some("Sky"));
}
