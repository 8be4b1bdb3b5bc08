//! API integration tests: a real server per test on port 0, a real SQLite file, real HTTP.

mod assessments;
mod auth;
mod curl_flow;
mod errors;
mod flow;
mod helpers;
mod openapi;
mod recordings;
#[path = "../support/wav.rs"]
mod wav;
