//! The one number format of the panel's fields: a value shows as its shortest decimal
//! (what was typed or written in a settings file), rounded half away from zero to at
//! most [`DECIMALS`] places, so that the same value shows the same digits however it
//! came, and a value typed reads back as typed.

/// The most decimal places a field shows.
pub const DECIMALS: usize = 3;

/// `value` as the panel shows it: `33`, `114.75`, `0.45`, `-106.139`.
pub fn shown(value: f64) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    // The shortest decimal that is this f32 (the settings' type), then rounded.
    rounded(&format!("{}", value as f32), DECIMALS)
}

/// A decimal number's text (no exponent) rounded half away from zero to `places`, with
/// no trailing zeros: the rounding is done on the digits, never on a binary value.
fn rounded(text: &str, places: usize) -> String {
    let (negative, digits) = match text.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, text),
    };
    let (whole, fraction) = digits.split_once('.').unwrap_or((digits, ""));
    let mut kept: Vec<u8> = whole.bytes().chain(fraction.bytes().take(places)).collect();
    let up = fraction.as_bytes().get(places).is_some_and(|d| *d >= b'5');
    if up {
        let mut at = kept.len();
        loop {
            if at == 0 {
                kept.insert(0, b'1');
                break;
            }
            at -= 1;
            if kept[at] == b'9' {
                kept[at] = b'0';
            } else {
                kept[at] += 1;
                break;
            }
        }
    }
    let places = fraction.len().min(places);
    let split = kept.len() - places;
    let whole = String::from_utf8_lossy(&kept[..split]).into_owned();
    let fraction = String::from_utf8_lossy(&kept[split..]);
    let fraction = fraction.trim_end_matches('0');
    let number = match fraction.is_empty() {
        true => whole,
        false => format!("{whole}.{fraction}"),
    };
    let zero = number.bytes().all(|b| b == b'0' || b == b'.');
    match negative && !zero {
        true => format!("-{number}"),
        false => number,
    }
}

/// An angle in degrees as shown, within −180° to 180° (a turning light's angle grows
/// past a turn; the direction is the same).
pub fn wrapped_degrees(degrees: f64) -> f64 {
    let wrapped = (degrees + 180.0).rem_euclid(360.0) - 180.0;
    // 180 rather than −180: a value typed as 180 reads back as typed.
    if wrapped == -180.0 && degrees > 0.0 {
        180.0
    } else {
        wrapped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_value_shows_the_same_digits_however_it_came() {
        // Typed 114.75 into a 0–255 field is stored as 114.75 / 255, and shown × 255.
        let typed = f64::from((114.75f64 / 255.0) as f32) * 255.0;
        let default = f64::from(0.45f32) * 255.0;
        assert_eq!(shown(typed), "114.75");
        assert_eq!(shown(default), "114.75");
        assert_eq!(shown(f64::from(0.45f32)), "0.45");
        assert_eq!(shown(f64::from(33.0f32 / 255.0) * 255.0), "33");
        assert_eq!(shown(25.0), "25");
        assert_eq!(shown(-0.0001), "0");
    }

    #[test]
    fn rounding_is_half_away_from_zero_on_the_digits() {
        assert_eq!(rounded("1.0005", 3), "1.001");
        assert_eq!(rounded("-1.0005", 3), "-1.001");
        assert_eq!(rounded("2.675", 2), "2.68"); // 2.675 is 2.67499… in binary
        assert_eq!(rounded("9.9996", 3), "10");
        assert_eq!(rounded("-106.1394", 3), "-106.139");
        assert_eq!(rounded("229.5", 0), "230");
        assert_eq!(rounded("1000000000000000", 3), "1000000000000000");
    }

    #[test]
    fn angles_are_shown_within_a_turn() {
        assert_eq!(shown(wrapped_degrees(-466.139)), "-106.139");
        assert_eq!(shown(wrapped_degrees(-106.139)), "-106.139");
        assert_eq!(wrapped_degrees(200.0), -160.0);
        assert_eq!(wrapped_degrees(180.0), 180.0);
        assert_eq!(wrapped_degrees(-180.0), -180.0);
        assert_eq!(wrapped_degrees(25.0), 25.0);
    }
}
