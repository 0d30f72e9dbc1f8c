//! The fleet-level learned baselines of the paper, MAPDP and CAMP (`docs/BASELINES.md`),
//! in the same layout as the BFPRL policy's: the networks ([`model`] with what both
//! share, [`mapdp`], [`camp`]), the data ([`data`]), episodes over the core's fleet
//! environment ([`rollout`]), each model's own training algorithm ([`training`]) and the
//! ONNX export to `sward_policy::fleet_contract` ([`export`]).

pub mod camp;
pub mod data;
pub mod export;
pub mod mapdp;
pub mod model;
pub mod rollout;
pub mod training;
