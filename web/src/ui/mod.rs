//! The Leptos components: the shell (`app`), the signals and the one path of edits
//! (`workbench`), the map and its tools (`map`, `canvas`, `tile_images`), the panels
//! (`panels`), the results (`results`, `plot_canvas`, `campaign`), downloads (`download`) and the
//! page's side of the planning worker (`worker_client`). Effects here only synchronize
//! with the outside world; what they show comes from `state`.

pub mod app;
pub mod campaign;
pub mod canvas;
pub mod download;
pub mod map;
pub mod panels;
pub mod plot_canvas;
pub mod results;
pub mod tile_images;
pub mod workbench;
pub mod worker_client;
