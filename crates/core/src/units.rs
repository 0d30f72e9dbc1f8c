//! Figures for people (docs/FIELD.md, "Units for people"): thousands separators, percentages,
//! durations in minutes, areas in m² and hectares, seed in kg and kg/ha, battery energy in
//! Wh and as a share of the battery. Files keep SI units; these are for what a person
//! reads: the page, the command line's text, KML descriptions.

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

/// Square metres in a hectare.
pub const M2_PER_HA: f64 = 10_000.0;
/// Joules in a watt-hour.
pub const J_PER_WH: f64 = 3_600.0;

/// An area as `1,571 m² (0.16 ha)`.
pub fn area(m2: f64) -> String {
    format!("{} m² ({:.2} ha)", grouped(m2, 0), m2 / M2_PER_HA)
}

/// Seed as `12.30 kg`, with its rate over `area_m2` where that is positive:
/// `12.30 kg (78.3 kg/ha)`.
pub fn seed(kg: f64, area_m2: f64) -> String {
    if area_m2 > 0.0 {
        format!("{kg:.2} kg ({:.1} kg/ha)", kg / (area_m2 / M2_PER_HA))
    } else {
        format!("{kg:.2} kg")
    }
}

/// Battery energy as `1,100 Wh`, with its share of `capacity_j` where that is
/// positive: `1,100 Wh (41.2 % of the battery)`.
pub fn battery(energy_j: f64, capacity_j: f64) -> String {
    let wh = grouped(energy_j / J_PER_WH, 0);
    if capacity_j > 0.0 {
        format!(
            "{wh} Wh ({} of the battery)",
            percent(energy_j / capacity_j)
        )
    } else {
        format!("{wh} Wh")
    }
}

/// A length as `3.42 km`, or `850 m` under a kilometre.
pub fn length(m: f64) -> String {
    if m.abs() >= 1000.0 {
        format!("{:.2} km", m / 1000.0)
    } else {
        format!("{m:.0} m")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn people_read_hectares_kilograms_watt_hours_and_minutes() {
        assert_eq!(area(15_707.96), "15,708 m² (1.57 ha)");
        assert_eq!(seed(12.3, 15_707.96), "12.30 kg (7.8 kg/ha)");
        assert_eq!(seed(1.0, 0.0), "1.00 kg");
        assert_eq!(
            battery(3_960_000.0, 9_610_000.0),
            "1,100 Wh (41.2 % of the battery)"
        );
        assert_eq!(battery(7200.0, 0.0), "2 Wh");
        assert_eq!(length(3420.0), "3.42 km");
        assert_eq!(length(850.4), "850 m");
        assert_eq!(duration(725.0), "12 min 05 s");
        assert_eq!(grouped(-1234.5, 1), "-1,234.5");
    }
}
