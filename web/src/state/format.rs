//! How the metrics table writes numbers: thousands separators, percentages, durations,
//! and a readable text colour over a route colour.

/// `value` rounded to `decimals` places with `,` between thousands, e.g. `9,610,000`.
pub fn grouped(value: f64, decimals: usize) -> String {
    if !value.is_finite() {
        return value.to_string();
    }
    let text = format!("{:.*}", decimals, value.abs());
    let (whole, fraction) = match text.split_once('.') {
        Some((whole, fraction)) => (whole, Some(fraction)),
        None => (text.as_str(), None),
    };
    let mut out = String::with_capacity(text.len() + whole.len() / 3 + 1);
    let negative = value < 0.0 && text.chars().any(|c| c.is_ascii_digit() && c != '0');
    if negative {
        out.push('-');
    }
    for (k, digit) in whole.chars().enumerate() {
        if k > 0 && (whole.len() - k) % 3 == 0 {
            out.push(',');
        }
        out.push(digit);
    }
    if let Some(fraction) = fraction {
        out.push('.');
        out.push_str(fraction);
    }
    out
}

/// A ratio in `[0, 1]` as a percentage with one decimal, e.g. `83.4 %`.
pub fn percent(ratio: f64) -> String {
    format!("{:.1} %", ratio * 100.0)
}

/// A duration in seconds as `45 s`, `12 min 05 s` or `1 h 02 min`.
pub fn duration(seconds: f64) -> String {
    if !seconds.is_finite() || seconds < 0.0 {
        return "–".to_string();
    }
    let total = seconds.round() as u64;
    let (hours, minutes, secs) = (total / 3600, total / 60 % 60, total % 60);
    if hours > 0 {
        format!("{hours} h {minutes:02} min")
    } else if minutes > 0 {
        format!("{minutes} min {secs:02} s")
    } else {
        format!("{secs} s")
    }
}

/// Black or white, whichever reads better on the `#rrggbb` background `colour`.
pub fn text_colour_on(colour: &str) -> &'static str {
    let hex = colour.trim_start_matches('#');
    let channel = |k: usize| {
        hex.get(2 * k..2 * k + 2)
            .and_then(|pair| u8::from_str_radix(pair, 16).ok())
            .map_or(0.0, |v| f64::from(v) / 255.0)
    };
    let luminance = 0.299 * channel(0) + 0.587 * channel(1) + 0.114 * channel(2);
    if luminance > 0.6 {
        "#000000"
    } else {
        "#ffffff"
    }
}

/// Replaces every character that is awkward in a file name by `_`.
pub fn file_name_safe(text: &str) -> String {
    let safe: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | '+') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if safe.is_empty() {
        "sward".to_string()
    } else {
        safe
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_thousands() {
        assert_eq!(grouped(9_610_000.0, 0), "9,610,000");
        assert_eq!(grouped(999.0, 0), "999");
        assert_eq!(grouped(1234.567, 1), "1,234.6");
        assert_eq!(grouped(-1234.0, 0), "-1,234");
        assert_eq!(grouped(-0.01, 0), "0");
        assert_eq!(grouped(0.0, 2), "0.00");
    }

    #[test]
    fn writes_percentages_and_durations() {
        assert_eq!(percent(0.834), "83.4 %");
        assert_eq!(duration(45.2), "45 s");
        assert_eq!(duration(725.0), "12 min 05 s");
        assert_eq!(duration(3720.0), "1 h 02 min");
        assert_eq!(duration(f64::NAN), "–");
    }

    #[test]
    fn picks_readable_text() {
        assert_eq!(text_colour_on("#f0e442"), "#000000");
        assert_eq!(text_colour_on("#0072b2"), "#ffffff");
        assert_eq!(text_colour_on("#000000"), "#ffffff");
    }
}
