//! Colours shared by the GeoJSON export and the web canvas, so a plan looks the same
//! in a GeoJSON viewer and in the workbench.

/// One colour per UAV, cycled (a colour-blind-safe qualitative palette).
pub const UAV_COLOURS: [&str; 10] = [
    "#0072b2", "#e69f00", "#009e73", "#cc79a7", "#56b4e9", "#d55e00", "#f0e442", "#000000",
    "#999933", "#882255",
];

/// The colour of UAV `uav`.
pub fn uav_colour(uav: usize) -> &'static str {
    UAV_COLOURS[uav % UAV_COLOURS.len()]
}

/// Fill colour of a region by degradation: pale yellow-green for light degradation,
/// through ochre, to deep brown for severe; grey outside the restorable band.
pub fn degradation_colour(degradation: f64, eligible: bool) -> String {
    if !eligible {
        return "#9e9e9e".to_string();
    }
    let t = ((degradation - 0.3) / 0.5).clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        lerp(199.0, 120.0),
        lerp(233.0, 66.0),
        lerp(140.0, 18.0)
    )
}
