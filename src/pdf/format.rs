//! Figures in the words and digits of the dashboard: `num` and `int` mirror `static/format.js` (a test runs
//! both on the same values), the class labels mirror its `CLASSES`.

/// Three significant figures, exponent notation only below 1e-4 and from 1e6 — `format.js`'s `num`:
/// JavaScript's `Number(v.toPrecision(3))` printed as the shortest decimal, else `v.toExponential(2)`.
/// Ties round away from zero, as `toPrecision` does ("pick the larger n"), not to even as Rust's `{:e}`.
pub fn num(value: f64) -> String {
    num_digits(value, 3)
}

/// [`num`] for an optional figure: "—" when absent.
pub fn opt_num(value: Option<f64>) -> String {
    value.map_or_else(|| "—".to_owned(), num)
}

/// `format.js`'s `num(value, digits)`.
pub fn num_digits(value: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if value.is_nan() {
        return "—".into();
    }
    if value == 0.0 {
        return "0".into();
    }
    if value.is_infinite() {
        return if value > 0.0 { "Infinity" } else { "-Infinity" }.into();
    }
    let sign = if value < 0.0 { "-" } else { "" };
    let abs = value.abs();
    let (mantissa, exponent) = round_significant(abs, digits);
    if !(1e-4..1e6).contains(&abs) {
        // toExponential(digits - 1): d.dd e±x, trailing zeros kept.
        let (first, rest) = mantissa.split_at(1);
        let point = if rest.is_empty() { "" } else { "." };
        let exp_sign = if exponent < 0 { "-" } else { "+" };
        return format!("{sign}{first}{point}{rest}e{exp_sign}{}", exponent.abs());
    }
    // Decimal notation of mantissa × 10^(exponent − digits + 1), trailing fraction zeros dropped.
    let shift = exponent - (digits as i32 - 1);
    let body = if shift >= 0 {
        format!("{mantissa}{}", "0".repeat(shift as usize))
    } else {
        let frac_len = (-shift) as usize;
        let padded = if mantissa.len() <= frac_len {
            format!("{}{mantissa}", "0".repeat(frac_len - mantissa.len() + 1))
        } else {
            mantissa.clone()
        };
        let (int_part, frac) = padded.split_at(padded.len() - frac_len);
        let frac = frac.trim_end_matches('0');
        if frac.is_empty() {
            int_part.to_owned()
        } else {
            format!("{int_part}.{frac}")
        }
    };
    format!("{sign}{body}")
}

/// `abs` (finite, > 0) rounded to `digits` significant digits, half away from zero on its exact binary
/// value: the digits and the decimal exponent of the first one.
fn round_significant(abs: f64, digits: usize) -> (String, i32) {
    // 30 significant digits are exact enough: an f64 that is not an exact tie differs from one within
    // its first 17 significant digits, so the digit after the kept ones decides correctly.
    let exact = format!("{abs:.29e}");
    let (mantissa, exp) = exact.split_once('e').unwrap_or((exact.as_str(), "0"));
    let mut exponent: i32 = exp.parse().unwrap_or(0);
    let all: Vec<u8> = mantissa.bytes().filter(u8::is_ascii_digit).collect();
    let mut kept: Vec<u8> = all.iter().take(digits).map(|d| d - b'0').collect();
    if all.get(digits).is_some_and(|&d| d >= b'5') {
        let mut i = kept.len();
        loop {
            if i == 0 {
                kept.insert(0, 1);
                kept.truncate(digits);
                exponent += 1;
                break;
            }
            i -= 1;
            if kept[i] == 9 {
                kept[i] = 0;
            } else {
                kept[i] += 1;
                break;
            }
        }
    }
    (
        kept.iter().map(|d| char::from(b'0' + d)).collect(),
        exponent,
    )
}

/// Whole numbers with thousands separators (`format.js`'s `int`: `Math.round`, en-GB grouping).
pub fn int(value: f64) -> String {
    if !value.is_finite() {
        return "—".into();
    }
    let rounded = (value + 0.5).floor();
    let digits = format!("{:.0}", rounded.abs());
    let mut grouped = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            grouped.push(',');
        }
        grouped.push(c);
    }
    // Math.round keeps the sign of a negative number that rounds to zero, and en-GB prints it: "-0".
    if rounded < 0.0 || (rounded == 0.0 && value.is_sign_negative()) {
        format!("-{grouped}")
    } else {
        grouped
    }
}

/// The reader's words for a contract class (`format.js`'s `CLASSES`), and its tone.
pub fn class_label(code: &str) -> (&'static str, Tone) {
    match code {
        "low" => ("Low probability of adverse effects", Tone::Ok),
        "moderate" => ("Moderate probability of adverse effects", Tone::Warn),
        "high" => ("High probability of adverse effects", Tone::Bad),
        "below_action" => ("Below the exposure action value", Tone::Ok),
        "above_action" => ("Above the exposure action value", Tone::Warn),
        "above_limit" => ("Above the exposure limit value", Tone::Bad),
        _ => ("Not assessed", Tone::None),
    }
}

/// How a class is coloured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tone {
    Ok,
    Warn,
    Bad,
    None,
}

/// The snake_case contract spelling of a serialisable enum (`below_action`, `less_severe`).
pub fn code<T: serde::Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(_) => "—".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_significant_figures_as_javascript_prints_them() {
        // Each expected string is what `Number(v.toPrecision(3))` / `v.toExponential(2)` print.
        let cases = [
            (0.512_345, "0.512"),
            (1234.5, "1230"),
            (999_999.0, "1000000"),
            (1_234_567.0, "1.23e+6"),
            (0.000_123_456, "0.000123"),
            (0.000_012_345, "1.23e-5"),
            (-0.0456, "-0.0456"),
            (1.125, "1.13"), // an exact binary tie: away from zero, where `{:.2}` gives 1.12
            (2.0, "2"),
            (0.1, "0.1"),
            (99.96, "100"),
            (9.9996e-5, "1.00e-4"),
        ];
        for (v, want) in cases {
            assert_eq!(num(v), want, "num({v})");
        }
        assert_eq!(num(0.0), "0");
        assert_eq!(num(f64::NAN), "—");
    }

    #[test]
    fn whole_numbers_are_grouped_in_thousands() {
        assert_eq!(int(1_234_567.0), "1,234,567");
        assert_eq!(int(999.0), "999");
        assert_eq!(int(1000.0), "1,000");
        assert_eq!(int(2.5), "3");
        assert_eq!(int(-0.0456), "-0");
    }
}
