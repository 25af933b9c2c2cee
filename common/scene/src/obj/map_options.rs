//! A texture map line's options (`map_Kd -s 2 2 1 -clamp on wood.png`), so that the
//! file name is what follows them. The lab applies `-s` (scale) and `-o` (offset) of
//! the texture coordinates; the others are named in a warning and ignored.

/// One map line, read.
pub(super) struct Map {
    /// The file name, which may hold spaces.
    pub file: String,
    /// `-s` and `-o` as "su sv ou ov", when either is not the identity.
    pub transform: Option<String>,
    /// The options that were given but are not applied, for the user.
    pub warning: Option<String>,
}

/// The options of the MTL format's texture maps.
const OPTIONS: [&str; 15] = [
    "-s",
    "-o",
    "-t",
    "-mm",
    "-blendu",
    "-blendv",
    "-cc",
    "-clamp",
    "-bm",
    "-boost",
    "-texres",
    "-imfchan",
    "-type",
    "-halo",
    "-colorspace",
];

/// Reads `KEY [OPTIONS] FILE`. An error says what is missing.
pub(super) fn parse(line: &str) -> Result<Map, String> {
    let mut rest = line.trim();
    let key = rest.split_whitespace().next().unwrap_or_default();
    rest = rest[key.len()..].trim_start();
    let mut options = Options {
        scale: [1.0; 2],
        offset: [0.0; 2],
        ignored: Vec::new(),
    };
    loop {
        let word = rest.split_whitespace().next().unwrap_or_default();
        // A word that is no option starts the file name (`-5.png` is a name).
        if !OPTIONS.contains(&word) {
            break;
        }
        rest = rest[word.len()..].trim_start();
        options.read(word, &mut rest)?;
    }
    if rest.is_empty() {
        return Err(format!("`{key}` names no file"));
    }
    let Options {
        scale,
        offset,
        ignored,
    } = options;
    let transform = (scale != [1.0; 2] || offset != [0.0; 2])
        .then(|| format!("{} {} {} {}", scale[0], scale[1], offset[0], offset[1]));
    let warning = (!ignored.is_empty()).then(|| {
        format!(
            "`{key}` option{} {} not supported by the lab, so ignored (it applies -s and -o)",
            if ignored.len() == 1 { "" } else { "s" },
            ignored.join(", ")
        )
    });
    Ok(Map {
        file: rest.to_string(),
        transform,
        warning,
    })
}

/// The options of one line, as far as they have been read.
struct Options {
    scale: [f32; 2],
    offset: [f32; 2],
    /// Options given with other than their default values, which the lab ignores.
    ignored: Vec<String>,
}

impl Options {
    /// Reads the values of option `word` off the front of `rest`.
    fn read(&mut self, word: &str, rest: &mut &str) -> Result<(), String> {
        let default = |values: &[String], default: &str| values.iter().all(|v| v == default);
        match word {
            "-s" | "-o" => {
                let values = take(rest, 3, true);
                if values.is_empty() {
                    return Err(format!("`{word}` takes 1 to 3 numbers"));
                }
                let numbers: Vec<f32> = values.iter().map(|v| v.parse().unwrap()).collect();
                let u = numbers[0];
                let v = numbers
                    .get(1)
                    .copied()
                    .unwrap_or(if word == "-s" { 1.0 } else { 0.0 });
                if word == "-s" {
                    self.scale = [u, v];
                } else {
                    self.offset = [u, v];
                }
            }
            "-t" => {
                let values = take(rest, 3, true);
                if !default(&values, "0") {
                    self.ignored.push(format!("-t {}", values.join(" ")));
                }
            }
            "-mm" => {
                let values = take(rest, 2, true);
                if values.first().is_some_and(|b| b != "0")
                    || values.get(1).is_some_and(|g| g != "1")
                {
                    self.ignored.push(format!("-mm {}", values.join(" ")));
                }
            }
            "-blendu" | "-blendv" | "-cc" | "-clamp" => {
                let values = take(rest, 1, false);
                let default_value = if matches!(word, "-blendu" | "-blendv") {
                    "on"
                } else {
                    "off"
                };
                if !default(&values, default_value) {
                    self.ignored.push(format!("{word} {}", values.join(" ")));
                }
            }
            _ => {
                let numeric = !matches!(word, "-imfchan" | "-type" | "-colorspace");
                let values = take(rest, 1, numeric);
                if !(word == "-bm" && default(&values, "1")) {
                    self.ignored.push(format!("{word} {}", values.join(" ")));
                }
            }
        }
        Ok(())
    }
}

/// Takes up to `count` words off the front of `rest`; with `numbers`, only finite
/// numbers (the first other word ends the values).
fn take(rest: &mut &str, count: usize, numbers: bool) -> Vec<String> {
    let is_number = |w: &str| w.parse::<f32>().is_ok_and(f32::is_finite);
    let mut values = Vec::new();
    for _ in 0..count {
        let Some(next) = rest.split_whitespace().next() else {
            break;
        };
        if numbers && !is_number(next) {
            break;
        }
        values.push(next.to_string());
        *rest = rest[next.len()..].trim_start();
    }
    values
}

#[cfg(test)]
mod tests {
    use super::parse;

    #[test]
    fn options_come_off_the_file_name() {
        let map = parse("map_Kd -s 2 2 2 my texture.png").unwrap();
        assert_eq!(map.file, "my texture.png");
        assert_eq!(map.transform.as_deref(), Some("2 2 0 0"));
        assert!(map.warning.is_none());
        let map = parse("map_Kd -clamp on -bm 1 -o 0.5 t.png").unwrap();
        assert_eq!(
            (map.file.as_str(), map.transform.as_deref()),
            ("t.png", Some("1 1 0.5 0"))
        );
        assert!(map.warning.unwrap().contains("-clamp on"));
        let map = parse("map_Bump -bm 0.3 n.png").unwrap();
        assert!(map.warning.unwrap().contains("-bm 0.3"));
        assert_eq!(parse("map_Kd plain.png").unwrap().file, "plain.png");
        assert_eq!(parse("map_Kd -5.png").unwrap().file, "-5.png");
        assert!(parse("map_Kd -s 2 2").is_err());
        assert!(parse("map_Kd -clamp on").is_err());
    }
}
