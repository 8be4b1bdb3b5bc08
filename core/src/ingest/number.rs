//! Decimal numbers as text writers print them, read at the speed the 8-hour file needs.
//!
//! Fast path for `[-+]digits[.digits]` with at most 19 significant digits: the digits (read eight at a
//! time, SWAR) form an integer m < 2^53, exact as a double, and the value is m · 10^−d with d ≤ 22. The
//! product with the rounded 10^−d is within one ulp of the correctly rounded m / 10^d (relative error
//! ≤ 2⁻⁵², a billion times below the f32 the samples are stored in); it replaces a division whose latency
//! was a third of the parse time on the 8-hour file. Anything else (exponents, long mantissas, `inf`,
//! `nan`) goes to fast-float2. [`parse_fixed`] is the loop-free variant for the shape loggers print
//! (1–7 digits either side of the mark), used by the CSV fast path.

const INV_POW10: [f64; 23] = [
    1e0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14,
    1e-15, 1e-16, 1e-17, 1e-18, 1e-19, 1e-20, 1e-21, 1e-22,
];

/// Eight bytes from `s[i..]`, padded with zero bytes (non-digits) past the end.
#[inline]
fn load8(s: &[u8], i: usize) -> u64 {
    match s.get(i..i + 8) {
        Some(b) => {
            let mut a = [0u8; 8];
            a.copy_from_slice(b);
            u64::from_le_bytes(a)
        }
        None => {
            let mut a = [0u8; 8];
            if let Some(rest) = s.get(i..) {
                for (o, &b) in a.iter_mut().zip(rest) {
                    *o = b;
                }
            }
            u64::from_le_bytes(a)
        }
    }
}

/// Reads a run of ASCII digits at `s[i..]` eight at a time (SWAR, no per-character branch): returns the
/// new end and folds the digits into `m`; `count` is the number of digits read.
#[inline(always)]
fn digits(s: &[u8], mut i: usize, m: &mut u64, count: &mut usize) -> usize {
    loop {
        let word = load8(s, i);
        let sub = word.wrapping_sub(0x3030_3030_3030_3030);
        let n = (non_digits(word).trailing_zeros() / 8) as usize;
        if n == 0 {
            return i;
        }
        // Keep the first n digit values, as the low-order end of an 8-digit number with leading zeros.
        let v = if n == 8 {
            sub
        } else {
            sub << (8 * (8 - n as u32))
        };
        let v = swar_value(v);
        *m = m.wrapping_mul(POW10_U64[n]).wrapping_add(v);
        *count += n;
        i += n;
        if n < 8 {
            return i;
        }
    }
}

/// Non-digit flags of a little-endian 8-byte word: the high bit of each byte below b'0' or above b'9'.
/// Carries and borrows only travel upwards from a flagged byte, so the lowest flagged byte is exact.
#[inline(always)]
fn non_digits(word: u64) -> u64 {
    let sub = word.wrapping_sub(0x3030_3030_3030_3030);
    (sub | word.wrapping_add(0x4646_4646_4646_4646)) & 0x8080_8080_8080_8080
}

/// The value of eight digit values (bytes 0–9, most significant first in memory).
#[inline(always)]
fn swar_value(v: u64) -> u64 {
    let v = v.wrapping_mul(10).wrapping_add(v >> 8);
    ((v & 0x0000_00FF_0000_00FF)
        .wrapping_mul(0x000F_4240_0000_0064)
        .wrapping_add(((v >> 16) & 0x0000_00FF_0000_00FF).wrapping_mul(0x0000_2710_0000_0001)))
        >> 32
}

/// A run of 1–7 digits at `s[i..]` that ends inside the same 8-byte word: its value and length.
#[inline(always)]
fn short_run(s: &[u8], i: usize) -> Option<(u64, usize)> {
    let word = u64::from_le_bytes(*s.get(i..)?.first_chunk::<8>()?);
    let n = (non_digits(word).trailing_zeros() / 8) as usize;
    if n == 0 || n == 8 {
        return None;
    }
    let sub = word.wrapping_sub(0x3030_3030_3030_3030);
    Some((swar_value(sub << (8 * (8 - n as u32))), n))
}

/// The shape data loggers print, `[-+]d.d` with 1–7 digits either side of the mark and at least 8
/// readable bytes after each digit run (the line slack): two word loads, no loop. It does not look past
/// the digits: the caller checks that a separator follows (an exponent `e` would extend the number).
/// Then it is bit-identical to [`parse_partial`] (same mantissa, same scaling); `None` means "use
/// [`parse_partial`]", not "not a number".
#[inline(always)]
pub fn parse_fixed(s: &[u8], decimal: u8) -> Option<(f64, usize)> {
    let first = *s.first()?;
    let neg = first == b'-';
    let start = usize::from(neg | (first == b'+'));
    let (int, n_int) = short_run(s, start)?;
    let mark = start + n_int;
    if *s.get(mark)? != decimal {
        return None;
    }
    let (frac, n_frac) = short_run(s, mark + 1)?;
    // < 10^14 < 2^53: exact as a double. Converted through i64, one instruction on x86-64, where a u64
    // conversion is a branchy sequence.
    let m = int * POW10_U64.get(n_frac)? + frac;
    let v = m as i64 as f64 * *INV_POW10.get(n_frac)?;
    Some((
        f64::from_bits(v.to_bits() | (u64::from(neg) << 63)),
        mark + 1 + n_frac,
    ))
}

const POW10_U64: [u64; 9] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
];

/// Parses the longest number at the start of `s` (with `decimal` as the decimal mark); returns the value
/// and the bytes used, or `None` when no number starts there.
#[inline(always)]
pub fn parse_partial(s: &[u8], decimal: u8) -> Option<(f64, usize)> {
    // Branch-free sign: the signs of x and y flip at random, a branch on them mispredicts half the time.
    let first = s.first().copied().unwrap_or(0);
    let neg = first == b'-';
    let start = usize::from(neg | (first == b'+'));
    let mut m: u64 = 0;
    let mut int_digits = 0usize;
    let mut i = digits(s, start, &mut m, &mut int_digits);
    let mut frac_digits = 0usize;
    if s.get(i) == Some(&decimal) {
        i = digits(s, i + 1, &mut m, &mut frac_digits);
    }
    let exponent_follows = matches!(s.get(i), Some(b'e' | b'E'));
    if int_digits + frac_digits == 0
        || int_digits + frac_digits > 19
        || m >= 1 << 53
        || exponent_follows
    {
        return slow(s, decimal);
    }
    let v = if frac_digits == 0 {
        m as i64 as f64
    } else {
        m as i64 as f64 * *INV_POW10.get(frac_digits)?
    };
    Some((f64::from_bits(v.to_bits() | (u64::from(neg) << 63)), i))
}

#[cold]
fn slow(s: &[u8], decimal: u8) -> Option<(f64, usize)> {
    if decimal == b'.' {
        return fast_float2::parse_partial::<f64, _>(s).ok();
    }
    // Rewrite the decimal mark on a short copy; numbers longer than 64 bytes are not numbers here.
    let mut buf = [0u8; 64];
    let n = s.len().min(buf.len());
    for (o, &b) in buf.iter_mut().zip(s.iter().take(n)) {
        *o = match b {
            b'.' => b'#',
            b if b == decimal => b'.',
            b => b,
        };
    }
    fast_float2::parse_partial::<f64, _>(buf.get(..n)?).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_fast_float_within_one_ulp() {
        let cases = [
            "0",
            "0.000000",
            "-0.5",
            "+1.25",
            "12345.678000",
            "1732780800001.111",
            "9.80665",
            "0.1",
            "0.3",
            "123456789012345678",
            "1e-3",
            "2.5E+2",
            "inf",
            "-nan",
            "1234567890123456789.5",
            "0.000000000000000000000001",
            "17.",
            ".5",
        ];
        for c in cases {
            let ours = parse_partial(c.as_bytes(), b'.');
            let theirs = fast_float2::parse_partial::<f64, _>(c).ok();
            match (ours, theirs) {
                (Some((a, n)), Some((b, m))) => {
                    let ulps = a.to_bits().abs_diff(b.to_bits());
                    assert!(ulps <= 1 || (a.is_nan() && b.is_nan()), "{c}: {a} vs {b}");
                    assert_eq!(n, m, "{c}");
                }
                (a, b) => assert_eq!(a.is_some(), b.is_some(), "{c}"),
            }
        }
        // The fixed-shape parser agrees bit for bit where it accepts, and declines the rest.
        for c in cases
            .iter()
            .chain(&["-12.5", "+0.000001", "1234567.1234567", "-0.000000"])
        {
            let padded = format!("{c}\n.......");
            if let Some((v, n)) = parse_fixed(padded.as_bytes(), b'.')
                && !matches!(padded.as_bytes()[n], b'e' | b'E')
            {
                let (w, m) = parse_partial(c.as_bytes(), b'.').unwrap();
                assert_eq!((v.to_bits(), n), (w.to_bits(), m), "{c}");
            }
        }
        assert_eq!(parse_fixed(b"-12.5,1.0\n.......", b'.'), Some((-12.5, 5)));
        assert_eq!(parse_fixed(b"2.5E+2,1\n.......", b'.'), Some((2.5, 3)));
        assert_eq!(parse_fixed(b"12345678.5\n.......", b'.'), None);
        assert_eq!(parse_fixed(b"17.\n.......", b'.'), None);
        assert_eq!(parse_fixed(b"1.5", b'.'), None);
        assert_eq!(parse_partial(b"0,25;1", b','), Some((0.25, 4)));
        assert_eq!(parse_partial(b"-1,5e1;", b','), Some((-15.0, 6)));
        assert_eq!(parse_partial(b"abc", b'.'), None);
        assert_eq!(parse_partial(b"-", b'.'), None);
        // Runs crossing the 8-byte words: every digit count up to 19, every decimal-point position.
        let all: String = (0..19)
            .map(|k| char::from(b'1' + (k * 7 % 9) as u8))
            .collect();
        for n in 1..=19 {
            for frac in 0..n {
                let text = if frac == 0 {
                    all[..n].to_string()
                } else {
                    format!("{}.{}", &all[..n - frac], &all[n - frac..n])
                };
                let want = text.parse::<f64>().unwrap();
                let (got, used) = parse_partial(format!("{text};9").as_bytes(), b'.').unwrap();
                assert!(
                    got.to_bits().abs_diff(want.to_bits()) <= 1,
                    "{text}: {got} vs {want}"
                );
                assert_eq!(used, text.len(), "{text}");
            }
        }
    }
}
