//! Webhooks (docs/integrator-guide.md "Webhooks"): a tenant subscribes a URL to event types; every event is written to a
//! durable outbox in the database in the transaction that makes it happen (one row per event and subscribed
//! webhook), and a delivery loop on every node POSTs each row, signed per the Standard Webhooks
//! specification, until the receiver answers 2xx or a day has passed.

/// The loop that claims due deliveries under a lease, POSTs them and schedules retries.
pub mod delivery;
/// The event types and the JSON bodies a receiver gets.
pub mod event;
/// `operator.day_above_action` / `operator.day_above_limit`: an operator's day compared with the EU values
/// after one of its assessments completed.
pub mod operator_days;
/// Standard Webhooks secrets (`whsec_…`) and `v1` signatures.
pub mod signing;
/// Which targets a webhook may have (server-side request forgery): the URL and the addresses it resolves to.
pub mod target;

pub use event::EventType;
