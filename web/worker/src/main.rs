//! The planning worker of Sward's web workbench, loaded by the page in a Web Worker (see
//! the library, [`sward_worker::run`]).

fn main() {
    sward_worker::run();
}
