//! `sward generate`: a paper scenario (U{m}-R{N}, workload, seed) as a
//! `sward-instance/1`, optionally georeferenced, with a landing site, ineligible regions,
//! no-fly zones and square polygons.

use anyhow::{bail, Result};
use sward_core::airframe::airframe;
use sward_core::model::limits::MAX_REGIONS;
use sward_core::{scenario, GeoOrigin, Point, Scenario};

use crate::args::{parse_origin, parse_point};
use crate::io::write_text;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[arg(long)]
    scenario: String,
    /// Circles per region (10, 15, 20, 25, 30 or 35); without it drawn per region.
    #[arg(long)]
    workload: Option<u32>,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Georeference the depot at LON,LAT.
    #[arg(long, value_parser = parse_origin, allow_hyphen_values = true)]
    origin: Option<GeoOrigin>,
    /// End every route at X,Y (metres) instead of the depot.
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    landing: Option<Point>,
    /// Add this many regions outside the restorable band (not counted in N).
    #[arg(long, default_value_t = 0)]
    ineligible: usize,
    /// Scatter this many no-fly zones over the field (docs/AIRSPACE.md); the regions
    /// under them stay, barred.
    #[arg(long, value_name = "K", default_value_t = 0)]
    no_fly: usize,
    /// Give every region a square polygon of its circles' area.
    #[arg(long)]
    polygons: bool,
    /// Fly a real airframe (`sward airframes`): its physics under the physical energy
    /// model, its battery, hopper and a 25 % reserve; the fleet size stays the scenario's.
    #[arg(long, value_name = "NAME")]
    airframe: Option<String>,
    #[arg(short, long, default_value = "-")]
    output: String,
}

pub fn run(args: Args) -> Result<()> {
    let scenario: Scenario = args.scenario.parse()?;
    if let Some(w) = args.workload {
        scenario::check_workload(w)?;
    }
    let mut instance = scenario.generate(args.workload, args.seed);
    instance.origin = args.origin;
    instance.landing = args.landing;
    let room = MAX_REGIONS - instance.regions.len();
    if args.ineligible > room {
        bail!(
            "--ineligible must be at most {room} (an instance holds at most {MAX_REGIONS} regions), got {}",
            args.ineligible
        );
    }
    scenario::add_ineligible(&mut instance, args.ineligible, args.seed);
    if args.no_fly > scenario::MAX_GENERATED_ZONES {
        bail!(
            "--no-fly must be at most {}, got {}",
            scenario::MAX_GENERATED_ZONES,
            args.no_fly
        );
    }
    scenario::add_no_fly(&mut instance, args.no_fly, args.seed);
    if args.polygons {
        scenario::add_square_polygons(&mut instance);
    }
    if let Some(name) = &args.airframe {
        airframe(name)
            .map_err(anyhow::Error::msg)?
            .apply(&mut instance);
    }
    // What the flags set is checked as the readers check a file (a landing site 1e308 m
    // away, say): no instance is written that `solve` would refuse.
    instance
        .check()
        .map_err(|e| anyhow::anyhow!("the instance these flags make is refused: {e}"))?;
    write_text(&args.output, &instance.to_json())
}
