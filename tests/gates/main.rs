//! The correctness gates of issue 4 §4 (one test binary: `cargo test --release --test gates`).

mod budget;
mod calibration;
mod cases;
mod closed;
mod closed_form;
mod dielectric;
mod external;
mod family;
mod identity;
mod matrix;
mod pilot;
mod planted_sensor;
mod rqmc;
mod threads;
mod walks;
