//! Numbers of an OBJ line, parsed exactly as `str::parse` parses them (what the MTL
//! reader gives for the same text), but quicker for what exporters write.

/// The first `N` words as numbers.
pub(super) fn floats<'a, const N: usize>(
    words: &mut impl Iterator<Item = &'a str>,
) -> Option<[f32; N]> {
    let mut values = [0.0; N];
    for value in &mut values {
        *value = parse_f32(words.next()?)?;
    }
    Some(values)
}

/// `text` as an `f32`, exactly as `str::parse` gives it, and quicker for what exporters
/// write. A plain decimal of at most 9 digits whose digits make
/// an integer up to 2^24 takes Clinger's fast path: that integer and the power of ten
/// are both exact in `f32`, so the one division rounds correctly. Anything else is
/// handed to `str::parse`.
pub(super) fn parse_f32(text: &str) -> Option<f32> {
    const POWERS_OF_TEN: [f32; 10] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9];
    let bytes = text.as_bytes();
    let (negative, digits) = match bytes.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, bytes),
    };
    let (mut integer, mut count, mut decimals, mut point) = (0u32, 0, 0, false);
    for &byte in digits {
        match byte {
            b'0'..=b'9' if count < 9 => {
                integer = integer * 10 + (byte - b'0') as u32;
                count += 1;
                decimals += point as usize;
            }
            b'.' if !point => point = true,
            _ => return text.parse().ok(),
        }
    }
    if count == 0 || integer > 1 << 24 {
        return text.parse().ok();
    }
    let value = integer as f32 / POWERS_OF_TEN[decimals];
    Some(if negative { -value } else { value })
}

/// An OBJ index (from 1, or negative counting back from the end) as an index into the
/// `count` items read so far; `None` for 0 or an item not (yet) defined. Digits with an
/// optional sign, as `isize::from_str` takes them.
pub(super) fn resolve(text: &[u8], count: usize) -> Option<u32> {
    let (negative, digits) = match text.split_first()? {
        (b'-', rest) => (true, rest),
        (b'+', rest) => (false, rest),
        _ => (false, text),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut number = 0i64;
    for &digit in digits {
        if !digit.is_ascii_digit() {
            return None;
        }
        number = number * 10 + (digit - b'0') as i64;
    }
    let index = if negative {
        count as i64 - number
    } else {
        number - 1
    };
    (0..count as i64).contains(&index).then_some(index as u32)
}

#[cfg(test)]
mod tests {
    use super::parse_f32;

    #[test]
    fn numbers_parse_exactly_as_str_parse_does() {
        let mut cases: Vec<String> = [
            "0",
            "-0",
            "1",
            "-1.5",
            "0.616580",
            "-0.754090",
            "1.",
            ".5",
            "-.5",
            ".",
            "-",
            "",
            "+1.5",
            "1e5",
            "1.5e-3",
            "inf",
            "NaN",
            "16777216",
            "16777217",
            "0.16777217",
            "123456789",
            "1234567890",
            "0.000000001",
            "1.2.3",
            "--1",
            "1-",
            "99999999.9",
        ]
        .map(String::from)
        .to_vec();
        // Pseudo-random decimals of 1 to 9 digits with the point anywhere.
        let mut seed = 12345u64;
        for _ in 0..200_000 {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let digits = 1 + (seed >> 60) as usize % 9;
            let mut text = format!("{:09}", (seed >> 20) % 1_000_000_000)[9 - digits..].to_string();
            let point = (seed >> 8) as usize % (digits + 1);
            text.insert(point, '.');
            if seed & 1 == 1 {
                text.insert(0, '-');
            }
            cases.push(text);
        }
        for text in &cases {
            let expected = text.parse::<f32>().ok();
            let got = parse_f32(text);
            assert_eq!(
                got.map(f32::to_bits),
                expected.map(f32::to_bits),
                "`{text}`"
            );
        }
    }
}
