//! API integration tests: a real server per test on port 0, a real SQLite file (or, with
//! `SPINEDOSE_TEST_BACKEND=postgres`, a real PostgreSQL database), real HTTP.

mod assessments;
mod assessments_csv;
mod audit;
mod auth;
mod auth_cache;
mod channels;
#[path = "../support/channels.rs"]
mod channels_data;
mod compressed;
mod curl_flow;
mod errors;
mod flow;
mod helpers;
mod limits;
mod limits_tenant;
mod openapi;
mod operators;
#[path = "../support/pdf.rs"]
mod pdf;
#[path = "../support/pg.rs"]
mod pg;
mod python_client;
mod recordings;
mod reports;
mod segments;
mod stall;
#[path = "../support/wav.rs"]
mod wav;
#[path = "../support/webhooks.rs"]
mod webhook_receiver;
mod webhooks;
mod week;
