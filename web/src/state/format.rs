//! How the metrics table writes numbers: thousands separators, percentages, durations,
//! and a readable text colour over a route colour.

/// Numbers for people, shared with the core's text and KML output.
pub use sward_core::units::{duration, grouped, percent};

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

/// Replaces every character that is awkward in a file name by `_` (the core's rule, which
/// names the exported missions too).
pub use sward_core::export::file_name_safe;

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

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
