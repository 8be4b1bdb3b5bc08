//! Assessments run as durable jobs: the assessment row is the job (status, attempts, lease), claimed by a
//! worker in a `BEGIN IMMEDIATE` transaction, kept alive by heartbeats, claimed again when its lease
//! expires (the worker crashed), and finished in the same transaction that inserts its only result row.

/// Claim, heartbeat, complete, fail and release: the SQL of the job life cycle.
pub mod queue;
/// The bounded pool: async loops that claim jobs and run the computation on blocking threads.
pub mod worker;
