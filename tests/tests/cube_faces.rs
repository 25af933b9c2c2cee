//! One rule for which file is a cube map's face, for the lab's renderer and the
//! reference alike: with `posx.png` beside `POSX.JPG`, `posx.jpg` or `POSX.PNG` (as
//! tools that export both, or a second export, leave them), the GPU's frame and the
//! probe show the same sky, the `.png` in lower case, and the lab warns, naming both
//! files and the one used.

use std::path::{Path, PathBuf};

use image::{ImageFormat, Rgb, RgbImage};
use lab_render::texture::CUBE_FACES;
use tests::scratch_dir;

/// The sky used: a warm red. The other file of each face is a cold blue.
const USED: Rgb<u8> = Rgb([200, 60, 40]);
const IGNORED: Rgb<u8> = Rgb([40, 60, 200]);

/// A cube map folder whose every face is there twice: `face.png` in [`USED`] and
/// `other(face)` in [`IGNORED`].
fn doubled(name: &str, other: impl Fn(&str) -> (String, ImageFormat)) -> PathBuf {
    let dir = scratch_dir(&format!("cube_faces_{name}"));
    for face in CUBE_FACES {
        let face_image = |colour| RgbImage::from_pixel(8, 8, colour);
        (face_image(USED))
            .save_with_format(dir.join(format!("{face}.png")), ImageFormat::Png)
            .unwrap();
        let (file, format) = other(face);
        (face_image(IGNORED))
            .save_with_format(dir.join(file), format)
            .unwrap();
    }
    dir
}

/// Runs a step's command line in the student's program.
fn run_step(n: usize, args: &[&str]) -> (bool, String, String) {
    tests::run_lab(env!("CARGO_BIN_EXE_lab_step"), n, args)
}

/// A probe's `name = value` line.
fn value(stdout: &str, name: &str) -> String {
    let prefix = format!("{name} = ");
    let line = stdout.lines().find(|l| l.starts_with(&prefix));
    line.unwrap_or_else(|| panic!("no {name} line in {stdout}"))[prefix.len()..].to_string()
}

/// A probe's vector, `(x, y, z)`.
fn vector(text: &str) -> [f64; 3] {
    let numbers: Vec<f64> = (text.trim_matches(['(', ')']).split(", "))
        .map(|n| n.parse().unwrap())
        .collect();
    [numbers[0], numbers[1], numbers[2]]
}

fn same_sky_and_a_warning(folder: &Path, other: impl Fn(&str) -> String) {
    let (ok, stdout, stderr) = run_step(
        8,
        &["--envmap", folder.to_str().unwrap(), "--probe", "480,320"],
    );
    assert!(ok, "{stderr}");
    // The probe's sky is the red one, and the GPU's frame is within the tolerance of it.
    let [r, _, b] = vector(&value(&stdout, "envSample"));
    assert!(r > 2.0 * b, "the probe samples the blue sky:\n{stdout}");
    let difference = value(&stdout, "difference");
    assert!(
        difference.starts_with("0 codes") || difference.starts_with("1 codes"),
        "the GPU's sky is not the probe's:\n{stdout}"
    );
    // One warning, naming both files of each face and the one used.
    let warning = format!(
        "warning: cube map folder {} has a face more than once: ",
        folder.display()
    );
    assert_eq!(stderr.matches(&warning).count(), 1, "{stderr}");
    for face in CUBE_FACES {
        let both = format!("{face}.png (used) and {}", other(face));
        assert!(stderr.contains(&both), "no warning for {face}:\n{stderr}");
    }
    assert!(
        stderr.contains("remove or rename the files not used"),
        "{stderr}"
    );
}

#[test]
fn a_png_beside_an_upper_case_jpg_is_the_face_for_the_gpu_and_the_probe() {
    let upper = |face: &str| format!("{}.JPG", face.to_uppercase());
    let folder = doubled("png_and_upper_jpg", |face| (upper(face), ImageFormat::Jpeg));
    same_sky_and_a_warning(&folder, upper);
}

#[test]
fn a_png_beside_a_jpg_is_the_face_for_the_gpu_and_the_probe() {
    let jpg = |face: &str| format!("{face}.jpg");
    let folder = doubled("png_and_jpg", |face| (jpg(face), ImageFormat::Jpeg));
    same_sky_and_a_warning(&folder, jpg);
}

#[test]
fn a_lower_case_png_beside_an_upper_case_one_is_the_face_for_the_gpu_and_the_probe() {
    let upper = |face: &str| format!("{}.PNG", face.to_uppercase());
    let folder = doubled("png_and_upper_png", |face| (upper(face), ImageFormat::Png));
    same_sky_and_a_warning(&folder, upper);
}

#[test]
fn a_face_there_once_gives_no_warning() {
    let folder = scratch_dir("cube_faces_once");
    for face in CUBE_FACES {
        let file = match face {
            "posx" => "POSX.JPG".to_string(),
            _ => format!("{face}.png"),
        };
        let format = ImageFormat::from_path(&file).unwrap();
        (RgbImage::from_pixel(8, 8, USED))
            .save_with_format(folder.join(file), format)
            .unwrap();
    }
    let (ok, stdout, stderr) = run_step(
        8,
        &["--envmap", folder.to_str().unwrap(), "--probe", "480,320"],
    );
    assert!(ok, "{stderr}");
    assert!(!stderr.contains("more than once"), "{stderr}");
    let difference = value(&stdout, "difference");
    assert!(
        difference.starts_with("0 codes") || difference.starts_with("1 codes"),
        "{stdout}"
    );
}
