//! Numbers as text for the OBJ writer: an `f32` as the shortest plain
//! decimal that reads back to the same `f32` (never an exponent: what `{}`
//! writes), four to five times faster than the standard formatting.
//!
//! The shortest digits come from `zmij` (the float printer `serde_json`
//! uses), which writes large and small numbers with an exponent; they are
//! laid out here as plain decimals. Where two shortest decimals are equally
//! close (an `f32` exactly halfway, such as 473.453125), `zmij` takes the
//! even last digit and `{}` the larger one: both read back to the same
//! `f32`. Writing an OBJ frame had been mostly the standard formatting.

/// Appends `x`, which must be finite, as its shortest round-trip plain decimal.
pub fn push_f32(out: &mut Vec<u8>, x: f32, buffer: &mut zmij::Buffer) {
    let s = buffer.format_finite(x).as_bytes();
    let (sign, s) = match s.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, s),
    };
    if sign {
        out.push(b'-');
    }
    match s.iter().position(|&c| c == b'e') {
        None => {
            // Plain decimal: drop the ".0" that marks an integer.
            out.extend_from_slice(s.strip_suffix(b".0").unwrap_or(s));
        }
        Some(e) => {
            // d[.ddd]e±N: digits with the decimal point after the first, moved by N.
            let (mantissa, exponent) = (&s[..e], &s[e + 1..]);
            let exponent: i32 = std::str::from_utf8(exponent).ok().and_then(|t| t.parse().ok()).unwrap_or(0);
            // At most 9 significant digits for an f32 (no allocation per number).
            let mut buf = [0u8; 16];
            let mut n = 0;
            for &c in mantissa.iter().filter(|&&c| c != b'.') {
                buf[n] = c;
                n += 1;
            }
            let digits = &buf[..n];
            let point = 1 + exponent;
            if point <= 0 {
                out.extend_from_slice(b"0.");
                out.extend(std::iter::repeat_n(b'0', (-point) as usize));
                out.extend_from_slice(digits);
            } else if point as usize >= digits.len() {
                out.extend_from_slice(digits);
                out.extend(std::iter::repeat_n(b'0', point as usize - digits.len()));
            } else {
                out.extend_from_slice(&digits[..point as usize]);
                out.push(b'.');
                out.extend_from_slice(&digits[point as usize..]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: f32, buffer: &mut zmij::Buffer, out: &mut Vec<u8>) {
        out.clear();
        push_f32(out, x, buffer);
        let text = std::str::from_utf8(out).unwrap();
        let std = format!("{x}");
        let back: f32 = text.parse().unwrap_or_else(|_| panic!("{text:?} is not a number"));
        assert_eq!(back.to_bits(), x.to_bits(), "{text} does not read back to {std}");
        assert!(!text.contains(['e', 'E']), "{text}: an exponent");
        // As short as the standard formatting, and the same but for the last digit of a tie.
        assert_eq!(text.len(), std.len(), "{text} against {std}");
        assert_eq!(text[..text.len() - 1], std[..std.len() - 1], "{text} against {std}");
    }

    #[test]
    fn every_kind_of_f32_reads_back_exactly_in_the_shortest_plain_decimal() {
        let (mut buffer, mut out) = (zmij::Buffer::new(), Vec::new());
        let special = [0.0, -0.0, 1.0, -1.0, 0.1, 1e-7, 1.5e-7, 123456.0, 1.2345e20, f32::MAX, f32::MIN, f32::MIN_POSITIVE, 1e-45, -1e-45, 1e7, 1e16, 12345678.0, 0.3333333, 9.999999e-5, 1e-4, 473.45312];
        for x in special {
            check(x, &mut buffer, &mut out);
        }
        // Every 4099th bit pattern: all exponents, signs and many mantissas.
        let mut bits = 0u64;
        while bits <= u32::MAX as u64 {
            let x = f32::from_bits(bits as u32);
            if x.is_finite() {
                check(x, &mut buffer, &mut out);
            }
            bits += 4099;
        }
    }
}
