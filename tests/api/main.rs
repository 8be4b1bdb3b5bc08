//! API integration tests: a real server per test on port 0, a real SQLite file, real HTTP.

mod assessments;
mod curl_flow;
mod auth;
mod errors;
mod flow;
mod helpers;
mod openapi;
mod recordings;
