//! The shipped learned models (`web/assets/policy/`), loaded as the worker and the command
//! line load them: the BFPRL policy and both fleet models. Shared by the policy's tests and
//! the worker's through `#[path]`.

use sward_policy::fleet_contract::{CAMP, MAPDP};
use sward_policy::{FleetPolicy, Models, Policy};

/// Every shipped model; panics (in a test) if one does not load.
pub fn shipped() -> Models {
    let fleet = |model, encoder: &[u8], decoder: &[u8], levels: &[u8]| {
        FleetPolicy::from_onnx(model, encoder, decoder, levels)
            .expect("the shipped fleet model loads")
    };
    Models {
        policy: Some(
            Policy::from_onnx(
                include_bytes!("../web/assets/policy/encoder.onnx"),
                include_bytes!("../web/assets/policy/decoder.onnx"),
            )
            .expect("the shipped policy loads"),
        ),
        fleet: vec![
            fleet(
                MAPDP,
                include_bytes!("../web/assets/policy/mapdp/encoder.onnx"),
                include_bytes!("../web/assets/policy/mapdp/decoder.onnx"),
                include_bytes!("../web/assets/policy/mapdp/levels.onnx"),
            ),
            fleet(
                CAMP,
                include_bytes!("../web/assets/policy/camp/encoder.onnx"),
                include_bytes!("../web/assets/policy/camp/decoder.onnx"),
                include_bytes!("../web/assets/policy/camp/levels.onnx"),
            ),
        ],
    }
}
